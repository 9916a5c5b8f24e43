// The figure canvas: PNG size and pHYs chunk (checked chunk by chunk, CRCs included, with
// Python's zlib), identical bytes for identical drawings in every format, SVG and PDF rendered
// back by rsvg-convert and pdftoppm, text placement in pixels, and the errors.
#include "graspscope/overlays/canvas.hpp"

#include <gtest/gtest.h>

#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

using testing::ScratchDir;

// Every chunk as "TYPE ok|bad [fields]", one a line; IHDR gives width height, pHYs x y unit.
constexpr char kPngChunks[] = R"(
import struct, sys, zlib
b = open(sys.argv[1], 'rb').read()
assert b[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
i = 8
while i < len(b):
    n, = struct.unpack('>I', b[i:i + 4])
    kind, data = b[i + 4:i + 8], b[i + 8:i + 8 + n]
    crc, = struct.unpack('>I', b[i + 8 + n:i + 12 + n])
    fields = ''
    if kind == b'IHDR':
        fields = ' %d %d' % struct.unpack('>II', data[:8])
    if kind == b'pHYs':
        fields = ' %d %d %d' % struct.unpack('>IIB', data)
    ok = zlib.crc32(kind + data) & 0xffffffff == crc
    print(kind.decode(), 'ok' if ok else 'bad', fields.strip())
    i += 12 + n
)";

std::string png_chunks(const std::filesystem::path& png) {
  const testing::CommandResult result =
      testing::run_python(kPngChunks, testing::shell_quote(png.string()));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return result.out;
}

// A square of 2 x 2 in at (1 in, 1 in), a dashed line and text.
void draw_sample(Canvas& canvas) {
  canvas.fill_rect({72, 72, 144, 144}, Rgb{31, 119, 180});
  canvas.stroke_line(300, 20, 300, 300, Rgb{0, 0, 0}, 1.0, LineStyle::kDashed);
  canvas.draw_text(300, 320, "threshold 0.002 \u2212 grasps", {.h_align = HAlign::kCenter});
}

// Share of pixels that are not white.
double ink_share(const PngImage& image) {
  std::size_t ink = 0;
  for (const Rgb& p : image.pixels) ink += (p.r < 250 || p.g < 250 || p.b < 250);
  return static_cast<double>(ink) / image.pixels.size();
}

TEST(Canvas, DefaultPngIs640x480WithPhysOf3937PixelsPerMetre) {
  ScratchDir dir;
  Canvas canvas(dir / "figure.png");
  EXPECT_DOUBLE_EQ(canvas.width_pt(), 460.8);
  EXPECT_DOUBLE_EQ(canvas.height_pt(), 345.6);
  draw_sample(canvas);
  EXPECT_FALSE(std::filesystem::exists(dir / "figure.png"));  // nothing before save()
  canvas.save();
  const std::string chunks = png_chunks(dir / "figure.png");
  // pHYs right after IHDR (before IDAT), every CRC right.
  EXPECT_EQ(chunks.rfind("IHDR ok 640 480\npHYs ok 3937 3937 1\n", 0), 0u) << chunks;
  EXPECT_LT(chunks.find("pHYs"), chunks.find("IDAT")) << chunks;
  EXPECT_EQ(chunks.find("bad"), std::string::npos) << chunks;
  EXPECT_NE(chunks.find("IEND ok"), std::string::npos) << chunks;
  const PngImage image = read_png_image(dir / "figure.png");
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
}

TEST(Canvas, PngFollowsTheDpi) {
  ScratchDir dir;
  Canvas canvas(dir / "figure.PNG", 3.0, 2.0, 300.0);
  draw_sample(canvas);
  canvas.save();
  EXPECT_EQ(png_chunks(dir / "figure.PNG").rfind("IHDR ok 900 600\npHYs ok 11811 11811 1\n", 0),
            0u);
  // The 2-inch square at (1 in, 1 in) is 600 px at 300 dpi.
  const PngImage image = read_png_image(dir / "figure.PNG");
  const Rgb inside = image.at(310, 310), outside = image.at(290, 310);
  EXPECT_LT(inside.r, 60);
  EXPECT_EQ(outside.r, 255);
  EXPECT_LT(image.at(895, 310).r, 60);  // at 2.98 in: the square reaches 3 in
}

TEST(Canvas, SameDrawingGivesSameBytesInEveryFormat) {
  ScratchDir dir;
  for (const std::string ext : {".png", ".svg", ".pdf"}) {
    // Canvases alive at once and one after them, so that anything numbered per process (cairo's
    // surface ids) would show.
    Canvas first(dir / ("a" + ext)), second(dir / ("b" + ext));
    draw_sample(first);
    draw_sample(second);
    second.save();
    first.save();
    {
      Canvas third(dir / ("c" + ext));
      draw_sample(third);
      third.save();
    }
    const std::string a = read_file(dir / ("a" + ext));
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, read_file(dir / ("b" + ext))) << ext;
    EXPECT_EQ(a, read_file(dir / ("c" + ext))) << ext;
  }
  EXPECT_EQ(read_file(dir / "a.pdf").find("CreationDate"), std::string::npos);
}

TEST(Canvas, SvgRendersBackWithRsvgConvert) {
  ScratchDir dir;
  Canvas canvas(dir / "figure.svg");
  draw_sample(canvas);
  canvas.save();
  const std::string svg = read_file(dir / "figure.svg");
  EXPECT_NE(svg.find("width=\"460.8pt\" height=\"345.6pt\""), std::string::npos);
  const testing::CommandResult result = testing::run_command(
      "rsvg-convert -f png -o " + testing::shell_quote((dir / "svg.png").string()) + " " +
      testing::shell_quote((dir / "figure.svg").string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const PngImage image = read_png_image(dir / "svg.png");
  EXPECT_NEAR(static_cast<double>(image.width) / image.height, 460.8 / 345.6, 0.01);
  EXPECT_GT(ink_share(image), 0.05);
  EXPECT_LT(ink_share(image), 0.5);
}

TEST(Canvas, PdfRendersBackWithPdftoppm) {
  ScratchDir dir;
  Canvas canvas(dir / "figure.pdf");
  draw_sample(canvas);
  canvas.save();
  EXPECT_EQ(read_file(dir / "figure.pdf").rfind("%PDF-", 0), 0u);
  const testing::CommandResult result = testing::run_command(
      "pdftoppm -png -r 100 -singlefile " + testing::shell_quote((dir / "figure.pdf").string()) +
      " " + testing::shell_quote((dir / "pdf").string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const PngImage image = read_png_image(dir / "pdf.png");
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
  EXPECT_GT(ink_share(image), 0.05);
  // Vector and raster output agree: the square spans 1..3 in, 100..300 px.
  EXPECT_LT(image.at(200, 200).r, 60);
  EXPECT_EQ(image.at(90, 200).r, 255);
}

TEST(Canvas, TextIsAlignedAndRotatedAboutItsAnchor) {
  ScratchDir dir;
  Canvas canvas(dir / "text.png", 6, 4, 72);  // one pixel per point: 432 x 288
  const TextStyle style{.size_pt = 20};
  const TextSize size = measure_text("MMMM", style);
  EXPECT_GT(size.width, 4 * 12.0);
  EXPECT_NEAR(measure_text("MMMM", {.size_pt = 40}).width, 2 * size.width, 1e-6);
  EXPECT_GT(size.ascent, size.descent);
  canvas.draw_text(300, 60, "MMMM",
                   {.size_pt = 20, .h_align = HAlign::kRight, .v_align = VAlign::kCenter});
  canvas.draw_text(
      40, 270, "MMMM",
      {.size_pt = 20, .h_align = HAlign::kLeft, .v_align = VAlign::kTop, .angle_deg = 90});
  canvas.save();
  const PngImage image = read_png_image(dir / "text.png");
  // The ink of each text within a box of the image.
  const auto ink = [&](int x0, int y0, int x1, int y1) {
    Rect box{1e9, 1e9, -1e9, -1e9};  // min x, min y, max x, max y
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        if (image.at(x, y).r >= 128) continue;
        box.x = std::min<double>(box.x, x), box.y = std::min<double>(box.y, y);
        box.width = std::max<double>(box.width, x), box.height = std::max<double>(box.height, y);
      }
    }
    return box;
  };
  const Rect right = ink(150, 0, image.width, 150);
  EXPECT_NEAR(right.width + 1, 300, 3);  // the last column drawn ends at the anchor
  EXPECT_NEAR(right.x, 300 - size.width, 3);
  EXPECT_NEAR((right.y + right.height + 1) / 2, 60, 3);  // capitals centred on the anchor
  // A quarter turn counter-clockwise: reads upwards from y = 270, right of x = 40 (its top).
  const Rect up = ink(0, 150, 150, image.height);
  EXPECT_NEAR(up.height + 1, 270, 3);
  EXPECT_NEAR(up.y, 270 - size.width, 3);
  EXPECT_GE(up.x, 40);
  EXPECT_LT(up.x, 40 + size.ascent);
}

TEST(Canvas, UnknownExtensionIsAnErrorNamingTheFileAndTheFormats) {
  ScratchDir dir;
  testing::expect_file_error([&] { Canvas canvas(dir / "figure.jpg"); }, dir / "figure.jpg",
                             "unknown figure format \".jpg\"; expected .png, .svg or .pdf");
  testing::expect_file_error([&] { Canvas canvas(dir / "figure"); }, dir / "figure",
                             "no file extension");
  EXPECT_FALSE(std::filesystem::exists(dir / "figure.jpg"));
}

TEST(Canvas, SizesMustBePositiveAndFitARaster) {
  EXPECT_THROW(Canvas("f.png", 0, 4.8), Error);
  EXPECT_THROW(Canvas("f.png", 6.4, -1), Error);
  EXPECT_THROW(Canvas("f.png", 6.4, 4.8, 0), Error);
  EXPECT_THROW(Canvas("f.png", 100, 4.8, 1000), Error);
}

TEST(Canvas, ReadingAMissingOrBrokenPngNamesTheFile) {
  ScratchDir dir;
  testing::expect_file_error([&] { read_png_image(dir / "missing.png"); }, dir / "missing.png", "");
  testing::write_text(dir / "broken.png", "not a png");
  testing::expect_file_error([&] { read_png_image(dir / "broken.png"); }, dir / "broken.png",
                             "cannot read PNG");
}

}  // namespace
}  // namespace graspscope::overlays
