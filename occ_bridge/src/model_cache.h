#pragma once
/// \file model_cache.h
/// The model cache of readStep (ReadOptions::cacheDir; private to the bridge). An entry holds
/// the ReadResult of one file (status, message, model) keyed by the FNV-1a hash of the file's
/// bytes, its size, kConversionVersion and the options that change the model (heal,
/// optimalBox); it is written whole to a temporary file and renamed into place, and on reading
/// its checksum, version, key and model are checked: an entry that fails any check is stale or
/// corrupt and is rebuilt from the file, never trusted.
#include <string>

#include "occ_bridge/step_reader.h"

namespace sv::occ::detail {

/// The conversion's version: part of every key, raised whenever readStep's model changes.
inline constexpr unsigned kConversionVersion = 1;

/// What the cache knows of a file: its entry's path, and the key fields.
struct CacheEntry {
  std::string file;                ///< the entry's path in the cache directory
  std::string content;             ///< the STEP file's bytes (hashed for the key)
  unsigned long long hash = 0;     ///< FNV-1a of the bytes, options and version
  bool readable = false;           ///< the STEP file could be read
};

/// The entry of `path` under options.cacheDir.
CacheEntry cacheEntry(const std::string& path, const ReadOptions& options);

/// The cached result of the entry: true and `out` filled when the entry exists and passes every
/// check; false otherwise, with `why` saying what failed ("" when there is no entry).
bool loadCached(const CacheEntry& entry, const std::string& path, ReadResult& out, std::string& why);

/// Store r (a result with a model) as the entry; false with `why` when it cannot be written.
bool storeCached(const CacheEntry& entry, const std::string& path, const ReadResult& r, std::string& why);

}  // namespace sv::occ::detail
