/// \file model_cache.cpp
#include "model_cache.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "shadowvol/model_io.h"

namespace sv::occ::detail {
namespace {

/// The first bytes of every entry.
constexpr char kMagic[8] = {'S', 'V', 'M', 'O', 'D', 'E', 'L', '\n'};

bool readWhole(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return !in.bad();
}

template <class T>
void append(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
bool take(const std::string& s, size_t& at, T& v) {
  if (s.size() - at < sizeof v) return false;
  std::memcpy(&v, s.data() + at, sizeof v);
  at += sizeof v;
  return true;
}

// The key's fields in the order they are hashed and stored.
std::string keyBytes(const CacheEntry& e, const ReadOptions& options) {
  std::string k;
  append(k, static_cast<std::uint32_t>(kConversionVersion));
  append(k, static_cast<std::uint32_t>(kModelBytesVersion));
  append(k, static_cast<std::uint64_t>(e.content.size()));
  append(k, static_cast<std::uint8_t>(options.heal));
  append(k, static_cast<std::uint8_t>(options.optimalBox));
  return k;
}

// The message without its "<path>: " (stored so that a copy of the file elsewhere reads the
// same), and back.
std::string messageTail(const std::string& message, const std::string& path) {
  const std::string head = path + ": ";
  return message.compare(0, head.size(), head) == 0 ? message.substr(head.size()) : message;
}

}  // namespace

CacheEntry cacheEntry(const std::string& path, const ReadOptions& options) {
  CacheEntry e;
  e.readable = readWhole(path, e.content);
  if (!e.readable) return e;
  e.hash = fnv1a64(keyBytes(e, options), fnv1a64(e.content));
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.svmodel", e.hash);
  e.file = (std::filesystem::path(options.cacheDir) / name).string();
  return e;
}

bool loadCached(const CacheEntry& entry, const std::string& path, ReadResult& out, std::string& why) {
  why.clear();
  std::string bytes;
  if (!std::filesystem::exists(entry.file) || !readWhole(entry.file, bytes)) return false;
  // magic | checksum of the rest | hash | status | message tail | model bytes
  size_t at = sizeof kMagic;
  std::uint64_t checksum = 0, hash = 0;
  std::int32_t status = 0;
  std::uint64_t tailSize = 0;
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0 || !take(bytes, at, checksum)) {
    why = "not a model cache entry";
    return false;
  }
  if (fnv1a64(bytes.substr(at)) != checksum) {
    why = "checksum mismatch (corrupt entry)";
    return false;
  }
  if (!take(bytes, at, hash) || hash != entry.hash || !take(bytes, at, status) || !take(bytes, at, tailSize) ||
      tailSize > bytes.size() - at) {
    why = "stale entry (another file, version or options)";
    return false;
  }
  const std::string tail = bytes.substr(at, tailSize);
  at += tailSize;
  Model m;
  const auto s = static_cast<ReadStatus>(status);
  if (!hasModel(s) || !modelFromBytes(bytes.substr(at), m)) {
    why = "unreadable model";
    return false;
  }
  m.source = path;
  out = ReadResult();
  out.status = s;
  out.message = path + ": " + tail;
  out.model = std::move(m);
  return true;
}

bool storeCached(const CacheEntry& entry, const std::string& path, const ReadResult& r, std::string& why) {
  std::string body;
  append(body, static_cast<std::uint64_t>(entry.hash));
  append(body, static_cast<std::int32_t>(r.status));
  const std::string tail = messageTail(r.message, path);
  append(body, static_cast<std::uint64_t>(tail.size()));
  body += tail;
  body += modelToBytes(r.model);
  std::string bytes(kMagic, sizeof kMagic);
  append(bytes, fnv1a64(body));
  bytes += body;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(entry.file).parent_path(), ec);
  const std::string temp = entry.file + ".tmp" + std::to_string(static_cast<long>(getpid()));
  {
    std::ofstream outFile(temp, std::ios::binary | std::ios::trunc);
    outFile.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!outFile) {
      why = "cannot write " + temp;
      std::filesystem::remove(temp, ec);
      return false;
    }
  }
  std::filesystem::rename(temp, entry.file, ec);
  if (ec) {
    why = "cannot write " + entry.file + ": " + ec.message();
    std::filesystem::remove(temp, ec);
    return false;
  }
  return true;
}

}  // namespace sv::occ::detail
