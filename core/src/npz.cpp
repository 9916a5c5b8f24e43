#include "graspscope/core/npz.hpp"

#include <libdeflate.h>
#include <minizip/unzip.h>
#include <minizip/zip.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope {
namespace fs = std::filesystem;

void write_npz(const fs::path& path, const NpzEntries& entries, bool compressed) {
  write_atomically(path, [&](const fs::path& tmp) {
    zipFile zip = zipOpen64(tmp.string().c_str(), APPEND_STATUS_CREATE);
    if (zip == nullptr) throw_file_error(path, "cannot create the zip archive");
    for (const auto& [name, array] : entries) {
      const std::string bytes = encode_npy(array);
      zip_fileinfo info;
      std::memset(&info, 0, sizeof info);
      info.tmz_date = {0, 0, 0, 1, 0, 1980};  // 1980-01-01, the zip epoch: reproducible bytes
      const std::string member = name + ".npy";
      int status = zipOpenNewFileInZip64(zip, member.c_str(), &info, nullptr, 0, nullptr, 0,
                                         nullptr, compressed ? Z_DEFLATED : 0,
                                         compressed ? Z_DEFAULT_COMPRESSION : 0, 1);
      if (status == ZIP_OK)
        status = zipWriteInFileInZip(zip, bytes.data(), static_cast<unsigned>(bytes.size()));
      if (status == ZIP_OK) status = zipCloseFileInZip(zip);
      if (status != ZIP_OK) {
        zipClose(zip, nullptr);
        throw_file_run_error(
            path, "cannot write member " + member + " (zip error " + std::to_string(status) + ")");
      }
    }
    if (zipClose(zip, nullptr) != ZIP_OK)
      throw_file_run_error(path, "cannot finish the zip archive");
  });
}

namespace {

// np.savez with no arrays writes a zip that is only its end record, which minizip cannot open
// (it finds the record at offset 0 and takes that for "not found").
bool is_empty_zip(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size < 22 || size > 22 + 0xffff) return false;
  const std::string bytes = read_file(path);
  auto u16 = [&](std::size_t at) {
    return static_cast<std::size_t>(static_cast<unsigned char>(bytes[at]) |
                                    static_cast<unsigned char>(bytes[at + 1]) << 8);
  };
  return bytes.compare(0, 4, "PK\x05\x06") == 0 && u16(8) == 0 && u16(10) == 0 &&
         bytes.size() == 22 + u16(20);
}

// The current member, opened raw, into bytes (sized to its uncompressed size): its compressed
// bytes read straight from the file at the offset minizip found (minizip's own reads copy them
// through a 16 KB buffer and compute a CRC of the compressed bytes, a tenth of an audit's
// time), deflated members inflated by libdeflate, about twice as fast as the zlib inside
// minizip (a 4 MB shard of depth images: 24 ms against 50), and the CRC checked; false when
// damaged or cut short.
bool read_member(std::FILE* file, unzFile zip, const unz_file_info64& info, int method,
                 std::string& bytes) {
  const std::uint64_t offset = unzGetCurrentFileZStreamPos64(zip);
  if (unzCloseCurrentFile(zip) != UNZ_OK) return false;
  std::unique_ptr<char[]> raw(new char[std::max<std::uint64_t>(info.compressed_size, 1)]);
  if (info.compressed_size > 0 &&
      (fseeko(file, static_cast<off_t>(offset), SEEK_SET) != 0 ||
       std::fread(raw.get(), 1, info.compressed_size, file) != info.compressed_size))
    return false;
  if (method == 0) {
    if (info.compressed_size != bytes.size()) return false;
    std::memcpy(bytes.data(), raw.get(), bytes.size());
  } else if (method == Z_DEFLATED) {
    thread_local const std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)>
        inflater(libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
    if (inflater == nullptr ||
        libdeflate_deflate_decompress(inflater.get(), raw.get(), info.compressed_size, bytes.data(),
                                      bytes.size(), nullptr) != LIBDEFLATE_SUCCESS)
      return false;
  } else {
    return false;
  }
  return libdeflate_crc32(0, bytes.data(), bytes.size()) == info.crc;
}

}  // namespace

NpzEntries read_npz(const fs::path& path) {
  require_readable_file(path);
  // unzOpen64 fails when it finds no end-of-central-directory record: not a zip, or a zip cut
  // short.
  unzFile zip = unzOpen64(path.string().c_str());
  if (zip == nullptr) {
    if (is_empty_zip(path)) return {};
    throw_file_error(path, "not an NPZ file (not a zip archive, or truncated)");
  }
  const std::uint64_t archive_size = fs::file_size(path);
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  NpzEntries entries;
  auto fail = [&](const std::string& what) {
    unzClose(zip);
    throw_file_error(path, what);
  };
  if (file == nullptr) fail("cannot be opened");
  std::setvbuf(file.get(), nullptr, _IONBF, 0);  // each member is one read of its own
  int status = unzGoToFirstFile(zip);
  for (; status == UNZ_OK; status = unzGoToNextFile(zip)) {
    unz_file_info64 info;
    if (unzGetCurrentFileInfo64(zip, &info, nullptr, 0, nullptr, 0, nullptr, 0) != UNZ_OK)
      fail("unreadable zip directory (damaged or truncated)");
    std::string member(info.size_filename, '\0');
    if (unzGetCurrentFileInfo64(zip, &info, member.data(), info.size_filename + 1, nullptr, 0,
                                nullptr, 0) != UNZ_OK)
      fail("unreadable zip directory (damaged or truncated)");
    if (info.uncompressed_size > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      fail(member + " is larger than 2 GiB, more than one read can hold");
    // Deflate expands at most 1032:1: a larger claim is a damaged or hostile directory, refused
    // before its buffer is allocated.
    if (info.uncompressed_size > 1032 * std::max<std::uint64_t>(info.compressed_size, 1) ||
        info.compressed_size > archive_size)
      fail("member " + member + " claims " + std::to_string(info.uncompressed_size) +
           " bytes, more than its " + std::to_string(info.compressed_size) +
           " compressed bytes can hold (damaged archive?)");
    int method = 0;
    if (unzOpenCurrentFile2(zip, &method, nullptr, /*raw=*/1) != UNZ_OK)
      fail("cannot open member " + member);
    std::string bytes(info.uncompressed_size, '\0');
    if (!read_member(file.get(), zip, info, method, bytes))
      fail("member " + member + " is corrupt or truncated");
    if (member.size() > 4 && member.compare(member.size() - 4, 4, ".npy") == 0)
      member.resize(member.size() - 4);
    // numpy.load keeps one of two members of a name, which one depends on the zip's order.
    for (const auto& entry : entries) {
      if (entry.first == member) fail("holds two members named " + member);
    }
    try {
      entries.emplace_back(member, decode_npy(bytes, path.string() + ":" + member));
    } catch (const Error&) {
      unzClose(zip);
      throw;
    }
  }
  if (status != UNZ_END_OF_LIST_OF_FILE) fail("unreadable zip directory (damaged or truncated)");
  unzClose(zip);
  return entries;
}

}  // namespace graspscope
