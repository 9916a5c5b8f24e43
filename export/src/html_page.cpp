#include "html_page.hpp"

#include <cstdint>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::exporting {

std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string figure_data_uri(const std::filesystem::path& figure) {
  return data_uri(read_file(figure), figure.extension() == ".svg" ? "image/svg+xml" : "image/png");
}

std::pair<double, double> png_page_inches(const std::filesystem::path& figure) {
  if (figure.extension() != ".png") return {0, 0};
  const std::string bytes = read_file(figure);
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  // The signature, then IHDR (width, height), then chunks up to the image data.
  if (bytes.size() < 33 || bytes.compare(12, 4, "IHDR") != 0) return {0, 0};
  const double width = be32(16), height = be32(20);
  for (std::size_t at = 8; at + 12 <= bytes.size();) {
    const std::uint32_t length = be32(at);
    const std::string type = bytes.substr(at + 4, 4);
    if (type == "IDAT" || at + 12 + length > bytes.size()) break;
    if (type == "pHYs" && length == 9 && bytes[at + 16] == 1) {  // unit: the metre
      const double x_per_m = be32(at + 8), y_per_m = be32(at + 12);
      if (x_per_m > 0 && y_per_m > 0)
        return {width / (x_per_m * 0.0254), height / (y_per_m * 0.0254)};
    }
    at += 12 + length;
  }
  return {0, 0};
}

std::string data_uri(const std::string& bytes, const std::string& mime) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = "data:" + mime + ";base64,";
  out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// Fills the template's markers, which it holds once each in this order, scanning on from each
// inserted text so that nothing inserted is ever taken for a marker.
std::string filled(std::string_view page,
                   const std::vector<std::pair<std::string_view, std::string_view>>& parts) {
  std::string out;
  std::size_t from = 0;
  for (const auto& [marker, with] : parts) {
    const std::size_t at = page.find(marker, from);
    GS_CHECK(at != std::string_view::npos, "a page template has its markers in order");
    out.append(page.substr(from, at - from)).append(with);
    from = at + marker.size();
  }
  return out.append(page.substr(from));
}

// JSON inside <script type="application/json">: every '<' (which JSON holds only inside strings)
// is written \u003c, so that no "</script>" or "<!--" in the data can end the element or change
// how the page is parsed; JSON reads it back as the same text.
std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump();
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace graspscope::exporting
