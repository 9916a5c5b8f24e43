#include "html_page.hpp"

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
