#include "grey_png.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::render {
namespace {

// What the libpng callbacks share: libpng's last error.
struct Decoding {
  char error[200] = {};
};

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* d = static_cast<Decoding*>(png_get_error_ptr(png));
  std::snprintf(d->error, sizeof d->error, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // ancillary chunks graspscope ignores

// What the header says, or false with d.error set where libpng refuses the file. libpng's
// errors come back by longjmp, so the frames that call setjmp hold only trivially destructible
// objects: the buffers are made between the two steps.
struct Header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
};

bool read_header(png_structp png, png_infop info, Header& header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  header = {png_get_image_width(png, info), png_get_image_height(png, info),
            png_get_bit_depth(png, info), png_get_color_type(png, info)};
  return true;
}

// The rows into rows, bytes_per_pixel (1, or 2 for 16-bit words, little-endian) a pixel.
bool read_rows(png_structp png, png_infop info, const Header& header, png_bytep* rows,
               std::size_t bytes_per_pixel) {
  if (setjmp(png_jmpbuf(png))) return false;
  if (header.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (header.bit_depth == 16) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != header.width * bytes_per_pixel)
    png_error(png, "unexpected row size");
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

// libpng's read and info structures, destroyed with the decoding.
struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  Reader(Decoding& d, std::FILE* file) {
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &d, on_error, on_warning);
    if (png) info = png_create_info_struct(png);
    if (!info) {
      png_destroy_read_struct(&png, nullptr, nullptr);
      throw std::bad_alloc();
    }
    png_init_io(png, file);  // read as libpng needs: a file's size bounds nothing here
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() { png_destroy_read_struct(&png, &info, nullptr); }
};

}  // namespace

cv::Mat read_grey_png(const std::filesystem::path& path, std::size_t max_pixels) {
  require_readable_file(path);
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  png_byte signature[8] = {};
  if (file == nullptr) throw_file_error(path, "cannot be opened");
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0)
    throw_file_error(path, "not a PNG image");
  Decoding d;
  Reader reader(d, file.get());
  png_set_sig_bytes(reader.png, 8);
  auto refuse = [&] {
    throw_file_error(path, std::string("not a readable PNG image: ") + d.error);
  };
  Header header;
  if (!read_header(reader.png, reader.info, header)) refuse();
  if (header.color_type != PNG_COLOR_TYPE_GRAY)
    throw_file_error(path, "expected a grey PNG (colour, palette or alpha channels found)");
  if (static_cast<std::size_t>(header.width) * header.height > max_pixels)
    throw_file_error(path, "a " + std::to_string(header.width) + " x " +
                               std::to_string(header.height) + " px image, more than the " +
                               std::to_string(max_pixels) + " px expected");
  const std::size_t bytes_per_pixel = header.bit_depth == 16 ? 2 : 1;
  const std::size_t row_bytes = header.width * bytes_per_pixel;
  std::vector<png_byte> data(header.height * row_bytes);
  std::vector<png_bytep> rows(header.height);
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = data.data() + r * row_bytes;
  if (!read_rows(reader.png, reader.info, header, rows.data(), bytes_per_pixel)) refuse();
  cv::Mat image(static_cast<int>(header.height), static_cast<int>(header.width), CV_16UC1);
  auto* out = image.ptr<std::uint16_t>();
  for (std::size_t i = 0; i < image.total(); ++i)
    out[i] = bytes_per_pixel == 2 ? static_cast<std::uint16_t>(data[2 * i] | data[2 * i + 1] << 8)
                                  : data[i];
  return image;
}

}  // namespace graspscope::render
