#include "graspscope/core/npz.hpp"

#include <minizip/unzip.h>
#include <minizip/zip.h>
#include <zlib.h>

#include <cstring>
#include <limits>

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
        throw_file_error(
            path, "cannot write member " + member + " (zip error " + std::to_string(status) + ")");
      }
    }
    if (zipClose(zip, nullptr) != ZIP_OK) throw_file_error(path, "cannot finish the zip archive");
  });
}

NpzEntries read_npz(const fs::path& path) {
  require_readable_file(path);
  unzFile zip = unzOpen64(path.string().c_str());
  if (zip == nullptr) throw_file_error(path, "not an NPZ file (not a zip archive)");
  NpzEntries entries;
  auto fail = [&](const std::string& what) {
    unzClose(zip);
    throw_file_error(path, what);
  };
  for (int status = unzGoToFirstFile(zip); status == UNZ_OK; status = unzGoToNextFile(zip)) {
    unz_file_info64 info;
    char name[512];
    if (unzGetCurrentFileInfo64(zip, &info, name, sizeof name, nullptr, 0, nullptr, 0) != UNZ_OK)
      fail("unreadable zip directory");
    std::string member = name;
    if (info.uncompressed_size > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      fail(member + " is larger than 2 GiB, more than one read can hold");
    if (unzOpenCurrentFile(zip) != UNZ_OK) fail("cannot open member " + member);
    std::string bytes(info.uncompressed_size, '\0');
    const int read =
        bytes.empty() ? 0
                      : unzReadCurrentFile(zip, bytes.data(), static_cast<unsigned>(bytes.size()));
    const int closed = unzCloseCurrentFile(zip);  // checks the CRC
    if (read != static_cast<int>(bytes.size()) || closed != UNZ_OK)
      fail("member " + member + " is corrupt or truncated");
    if (member.size() > 4 && member.compare(member.size() - 4, 4, ".npy") == 0)
      member.resize(member.size() - 4);
    try {
      entries.emplace_back(member, decode_npy(bytes, path.string() + ":" + member));
    } catch (const Error&) {
      unzClose(zip);
      throw;
    }
  }
  unzClose(zip);
  return entries;
}

}  // namespace graspscope
