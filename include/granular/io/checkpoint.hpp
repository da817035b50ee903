#pragma once
// Checkpoint files: a magic header, a format version, a payload and its checksum. Written to
// a temporary file, flushed to disk, then renamed over the old one, so a crash at any moment
// leaves either the previous checkpoint or the new one, never a torn file.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

#include <granular/io/binary_archive.hpp>

namespace granular {

inline constexpr char checkpoint_magic[8] = {'G', 'R', 'N', 'C', 'K', 'P', 'T', '1'};

/// FNV-1a over the payload: catches truncation and bit rot.
inline std::uint64_t fnv1a(const std::vector<unsigned char>& b) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : b) { h ^= c; h *= 1099511628211ull; }
  return h;
}

inline void write_checkpoint_file(const std::string& path, const binary_writer& payload) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw checkpoint_error("cannot write checkpoint '" + tmp + "'");
  const auto& b = payload.bytes();
  const std::uint64_t n = b.size(), h = fnv1a(b);
  bool ok = std::fwrite(checkpoint_magic, 1, 8, f) == 8 && std::fwrite(&n, sizeof n, 1, f) == 1 &&
            std::fwrite(b.data(), 1, b.size(), f) == b.size() && std::fwrite(&h, sizeof h, 1, f) == 1;
  ok = ok && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw checkpoint_error("failed to write checkpoint '" + path + "'");
  }
}

inline binary_reader read_checkpoint_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw checkpoint_error("cannot open checkpoint '" + path + "'");
  std::vector<unsigned char> all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (all.size() < 24 || !std::equal(checkpoint_magic, checkpoint_magic + 8, all.begin()))
    throw checkpoint_error("'" + path + "' is not a granular checkpoint");
  std::uint64_t n, h;
  std::memcpy(&n, all.data() + 8, 8);
  if (all.size() != 24 + n) throw checkpoint_error("checkpoint '" + path + "' is truncated");
  std::vector<unsigned char> payload(all.begin() + 16, all.begin() + 16 + static_cast<std::ptrdiff_t>(n));
  std::memcpy(&h, all.data() + 16 + n, 8);
  if (fnv1a(payload) != h) throw checkpoint_error("checkpoint '" + path + "' is corrupt (checksum)");
  return binary_reader(std::move(payload));
}

} // namespace granular
