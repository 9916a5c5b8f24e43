// The figure canvas: PNG size and pHYs chunk (checked chunk by chunk, CRCs included, with
// Python's zlib), identical bytes for identical drawings in every format, SVG and PDF rendered
// back by rsvg-convert and pdftoppm, text placement in pixels, SVG text as <text> elements (read
// back with Python's xml.etree, rendered back where the PNG puts it), PDF text extractable by
// poppler's pdftotext in embedded subset fonts (pdffonts), and the errors.
#include "graspscope/overlays/canvas.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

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

// Texts of every kind a figure draws: aligned, rotated, bold, coloured, under a clip, under a
// scaled user space, with XML's special characters and non-ASCII; a square drawn over one of them.
void draw_texts(Canvas& canvas) {
  canvas.fill_rect({20, 20, 200, 60}, Rgb{31, 119, 180});
  canvas.draw_text(30, 50, "left <&> \"quoted\" \u2212 0.5", {.size_pt = 12});
  canvas.draw_text(300, 40, "centre, bold",
                   {.size_pt = 9,
                    .bold = true,
                    .color = {214, 39, 40},
                    .h_align = HAlign::kCenter,
                    .v_align = VAlign::kTop});
  canvas.draw_text(
      420, 260, "right, up",
      {.size_pt = 14, .h_align = HAlign::kRight, .v_align = VAlign::kCenter, .angle_deg = 90});
  canvas.draw_text(200, 200, "tilted 30\u00b0",
                   {.size_pt = 10, .h_align = HAlign::kCenter, .angle_deg = 30});
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, 40, 120, 120, 40);
  cairo_clip(cr);
  canvas.draw_text(40, 150, "clipped at the right edge of its box", {.size_pt = 16});
  cairo_restore(cr);
  cairo_save(cr);
  cairo_translate(cr, 250, 280);
  cairo_scale(cr, 2, 2);
  canvas.draw_text(0, 0, "scaled", {.size_pt = 8, .v_align = VAlign::kBottom});
  cairo_restore(cr);
  canvas.draw_text(330, 150, "  covered  ", {.size_pt = 10, .within = true});
  canvas.fill_rect({320, 130, 30, 30}, Rgb{0, 0, 0});
  canvas.draw_text(60, 320, "", {});  // nothing to draw
}

// The SVG's elements in document order: [tag, text, {attributes}], namespaces left out.
constexpr char kSvgElements[] = R"(
import json, sys, xml.etree.ElementTree as ET
out = []
for e in ET.parse(sys.argv[1]).getroot().iter():
    attrib = {k.split('}')[-1]: v for k, v in e.attrib.items()}
    out.append([e.tag.split('}')[-1], e.text or '', attrib])
print(json.dumps(out))
)";

TEST(Canvas, SvgTextIsTextElementsInTheOrderDrawn) {
  ScratchDir dir;
  LayoutRecorder recorder;
  Canvas canvas(dir / "text.svg", 6, 4.5);
  draw_texts(canvas);
  canvas.save();
  ASSERT_EQ(recorder.pages().size(), 1u);
  std::vector<std::string> drawn;
  for (const LayoutBox& box : recorder.pages()[0].boxes)
    if (box.kind == BoxKind::kText) drawn.push_back(box.label);
  ASSERT_EQ(drawn.size(), 7u);
  const testing::CommandResult result =
      testing::run_python(kSvgElements, testing::quoted(dir / "text.svg"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json elements = nlohmann::json::parse(result.out);
  std::vector<std::string> texts;
  std::size_t covered = 0, cover = 0;  // the positions of the covered text and the square on it
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const std::string tag = elements[i][0];
    const nlohmann::json& attrib = elements[i][2];
    EXPECT_NE(tag, "symbol") << "glyph outlines";
    EXPECT_NE(tag, "use") << "glyph outlines";
    if (tag == "path" && attrib.value("style", "").find("fill:rgb(0%,0%,0%)") != std::string::npos)
      cover = i;
    if (tag != "text") continue;
    texts.push_back(elements[i][1]);
    if (texts.back() == "  covered  ") covered = i;
    EXPECT_EQ(attrib.value("font-family", ""), "DejaVu Sans");
    EXPECT_EQ(attrib.value("space", ""), "preserve");
  }
  EXPECT_EQ(texts, drawn);
  EXPECT_LT(covered, cover) << "the square drawn over a text lies over it";
  const auto text_element = [&](const std::string& text) {
    for (const nlohmann::json& e : elements)
      if (e[0] == "text" && e[1] == text) return e[2];
    return nlohmann::json::object();
  };
  const nlohmann::json left = text_element("left <&> \"quoted\" \u2212 0.5");
  EXPECT_EQ(left.value("font-size", ""), "12");
  EXPECT_EQ(left.value("transform", ""), "translate(30 50)");
  EXPECT_EQ(left.value("y", ""), "0");
  EXPECT_FALSE(left.contains("text-anchor"));
  EXPECT_FALSE(left.contains("font-weight"));
  const nlohmann::json bold = text_element("centre, bold");
  EXPECT_EQ(bold.value("font-weight", ""), "bold");
  EXPECT_EQ(bold.value("fill", ""), "#d62728");
  EXPECT_EQ(bold.value("text-anchor", ""), "middle");
  // VAlign::kTop: the baseline one ascent below the anchor.
  EXPECT_NEAR(std::stod(bold.value("y", "0")), measure_text("centre, bold", {.size_pt = 9}).ascent,
              1e-3);
  const nlohmann::json up = text_element("right, up");
  EXPECT_EQ(up.value("transform", ""), "translate(420 260) rotate(-90)");
  EXPECT_EQ(up.value("text-anchor", ""), "end");
  EXPECT_EQ(text_element("tilted 30\u00b0").value("transform", ""),
            "translate(200 200) rotate(-30)");
  EXPECT_EQ(text_element("scaled").value("transform", ""), "matrix(2 0 0 2 250 280)");
}

// The ink of a box of an image: how much is not the box's paper (its most common colour) and where
// its centre lies, in pixels.
struct Ink {
  double amount = 0, x = 0, y = 0;
};
Ink ink_in(const PngImage& image, const Rect& px) {
  const int x0 = std::max(0, static_cast<int>(px.x)), y0 = std::max(0, static_cast<int>(px.y));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(px.x + px.width)));
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(px.y + px.height)));
  std::map<std::tuple<int, int, int>, int> colours;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) ++colours[{image.at(x, y).r, image.at(x, y).g, image.at(x, y).b}];
  const auto paper = std::max_element(colours.begin(), colours.end(), [](auto& a, auto& b) {
                       return a.second < b.second;
                     })->first;
  Ink ink;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Rgb p = image.at(x, y);
      const double d = std::abs(p.r - std::get<0>(paper)) + std::abs(p.g - std::get<1>(paper)) +
                       std::abs(p.b - std::get<2>(paper));
      ink.amount += d, ink.x += d * (x + 0.5), ink.y += d * (y + 0.5);
    }
  if (ink.amount > 0) ink.x /= ink.amount, ink.y /= ink.amount;
  return ink;
}

TEST(Canvas, SvgTextRendersBackWhereThePngPutsIt) {
  ScratchDir dir;
  constexpr double kDpi = 150;
  LayoutRecorder recorder;
  for (const std::string ext : {".png", ".svg"}) {
    Canvas canvas(dir / ("text" + ext), 6, 4.5, kDpi);
    draw_texts(canvas);
    canvas.save();
  }
  const testing::CommandResult back = testing::render_back(dir / "text.svg", dir / "svg.png", kDpi);
  if (back.exit_code == 127) GTEST_SKIP() << back.err;
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const PngImage png = read_png_image(dir / "text.png"), svg = read_png_image(dir / "svg.png");
  ASSERT_NEAR(svg.width, png.width, 1);
  ASSERT_NEAR(svg.height, png.height, 1);
  const double px = kDpi / kPointsPerInch;
  for (const LayoutBox& box : recorder.pages()[0].boxes) {
    if (box.kind != BoxKind::kText || box.label.find("covered") != std::string::npos) continue;
    const Rect r{box.rect.x * px - 3, box.rect.y * px - 3, box.rect.width * px + 6,
                 box.rect.height * px + 6};
    const Ink a = ink_in(png, r), b = ink_in(svg, r);
    EXPECT_GT(a.amount, 0) << box.label;
    EXPECT_NEAR(b.amount / a.amount, 1, 0.25) << box.label;
    EXPECT_NEAR(b.x, a.x, 1.5) << box.label;
    EXPECT_NEAR(b.y, a.y, 1.5) << box.label;
  }
}

TEST(Canvas, PdfTextIsExtractableInEmbeddedSubsetFonts) {
  ScratchDir dir;
  LayoutRecorder recorder;
  Canvas canvas(dir / "text.pdf", 6, 4.5);
  draw_texts(canvas);
  canvas.save();
  if (testing::run_command("command -v pdftotext pdffonts").exit_code != 0)
    GTEST_SKIP() << "no poppler-utils";
  const testing::CommandResult text =
      testing::run_command("pdftotext -raw -enc UTF-8 " + testing::quoted(dir / "text.pdf") + " -");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  const auto squeezed = [](std::string s) {
    std::erase_if(s, [](unsigned char c) { return std::isspace(c); });
    return s;
  };
  const std::string extracted = squeezed(text.out);
  for (const LayoutBox& box : recorder.pages()[0].boxes) {
    // Clipped text stays whole in the PDF's text; the covered one is there too, under the square.
    if (box.kind != BoxKind::kText) continue;
    EXPECT_NE(extracted.find(squeezed(box.label)), std::string::npos) << box.label << "\n"
                                                                      << text.out;
  }
  const testing::CommandResult fonts =
      testing::run_command("pdffonts " + testing::quoted(dir / "text.pdf"));
  ASSERT_EQ(fonts.exit_code, 0) << fonts.err;
  // name type encoding emb sub uni object ID, after two lines of heading.
  std::istringstream lines(fonts.out);
  std::string line;
  std::vector<std::string> names;
  for (int i = 0; std::getline(lines, line); ++i) {
    if (i < 2) continue;
    std::istringstream fields(line);
    std::vector<std::string> f{std::istream_iterator<std::string>(fields), {}};
    ASSERT_GE(f.size(), 7u) << line;
    names.push_back(f[0]);
    EXPECT_EQ(f[f.size() - 5], "yes") << "embedded: " << line;
    EXPECT_EQ(f[f.size() - 4], "yes") << "a subset: " << line;
  }
  // Regular and bold, the regular one in two subsets (Latin-1 and the rest: the minus).
  std::vector<std::string> faces;
  for (const std::string& name : names) {
    EXPECT_EQ(name.find('+'), 6u) << name;  // a subset's tag, ABCDEF+
    faces.push_back(name.substr(7));
  }
  std::sort(faces.begin(), faces.end());
  EXPECT_EQ(faces, (std::vector<std::string>{"DejaVuSans", "DejaVuSans", "DejaVuSans-Bold"}))
      << fonts.out;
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
