#pragma once
/// \file model_io.h
/// A Model as bytes and back (the model cache of the command line, issue #17): every field,
/// doubles bit for bit, little-endian as the machine stores them (the bytes are read back on
/// the machine that wrote them).
#include <cstdint>
#include <string>

#include "shadowvol/model.h"

namespace sv {

/// Version of the byte layout; a reader refuses bytes of another.
inline constexpr std::uint32_t kModelBytesVersion = 1;

/// The model's bytes (Model::source included).
std::string modelToBytes(const Model& m);

/// The model from bytes made by modelToBytes; false (and `out` unspecified) when the bytes are
/// of another version, truncated, carry trailing data or describe an impossible model (counts
/// or indices out of range, invalid curves or surfaces).
bool modelFromBytes(const std::string& bytes, Model& out);

/// FNV-1a (64 bits) of the bytes: the cache's key of a file's content and checksum of an entry.
std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t seed = 14695981039346656037ull);

}  // namespace sv
