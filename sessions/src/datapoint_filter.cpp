#include "graspscope/sessions/datapoint_filter.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

struct DatapointFilter::Node {
  enum class Kind { kAnd, kOr, kNot, kCompare } kind = Kind::kCompare;
  std::unique_ptr<Node> left, right;  // kNot: left only
  std::string field;                  // kCompare: field op number
  std::string op;
  double number = 0.0;
};

namespace {

using Node = DatapointFilter::Node;

struct Token {
  enum class Kind { kName, kNumber, kOperator, kOpen, kClose, kEnd } kind;
  std::string text;
  std::size_t at = 0;
};

class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) { tokenize(); }

  std::unique_ptr<Node> parse() {
    auto root = parse_or();
    if (peek().kind != Token::Kind::kEnd) fail("'and', 'or' or the end");
    return root;
  }

  std::set<std::string> fields;

 private:
  [[noreturn]] void fail(const std::string& expected) const {
    const Token& t = peek();
    const std::string found = t.kind == Token::Kind::kEnd ? "the end" : "'" + t.text + "'";
    throw Error("filter \"" + text_ + "\": expected " + expected + " at character " +
                std::to_string(t.at + 1) + ", found " + found);
  }

  void tokenize() {
    std::size_t i = 0;
    while (i < text_.size()) {
      const unsigned char c = static_cast<unsigned char>(text_[i]);
      if (std::isspace(c)) {
        ++i;
      } else if (std::isalpha(c) || c == '_') {
        std::size_t j = i;
        while (j < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[j])) || text_[j] == '_'))
          ++j;
        tokens_.push_back({Token::Kind::kName, text_.substr(i, j - i), i});
        i = j;
      } else if (std::isdigit(c) || c == '.' || c == '-' || c == '+') {
        std::size_t j = i + 1;
        while (j < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[j])) || text_[j] == '.' ||
                ((text_[j] == '-' || text_[j] == '+') &&
                 (text_[j - 1] == 'e' || text_[j - 1] == 'E'))))
          ++j;
        tokens_.push_back({Token::Kind::kNumber, text_.substr(i, j - i), i});
        i = j;
      } else if (c == '(' || c == ')') {
        tokens_.push_back({c == '(' ? Token::Kind::kOpen : Token::Kind::kClose,
                           std::string(1, static_cast<char>(c)), i});
        ++i;
      } else if (c == '<' || c == '>' || c == '=' || c == '!') {
        const bool two = i + 1 < text_.size() && text_[i + 1] == '=';
        const std::string op = text_.substr(i, two ? 2 : 1);
        if (op == "=" || op == "!") {
          tokens_.push_back({Token::Kind::kOperator, op, i});
          pos_ = tokens_.size() - 1;
          fail("one of < <= > >= == !=");
        }
        tokens_.push_back({Token::Kind::kOperator, op, i});
        i += op.size();
      } else {
        tokens_.push_back({Token::Kind::kOperator, std::string(1, static_cast<char>(c)), i});
        pos_ = tokens_.size() - 1;
        fail("a field, a number, an operator or a parenthesis");
      }
    }
    tokens_.push_back({Token::Kind::kEnd, "", text_.size()});
    pos_ = 0;
  }

  const Token& peek() const { return tokens_[pos_]; }
  bool keyword(const char* word) const {
    return peek().kind == Token::Kind::kName && peek().text == word;
  }

  std::unique_ptr<Node> joined(Node::Kind kind, std::unique_ptr<Node> left,
                               std::unique_ptr<Node> right) {
    auto node = std::make_unique<Node>();
    node->kind = kind;
    node->left = std::move(left);
    node->right = std::move(right);
    return node;
  }

  std::unique_ptr<Node> parse_or() {
    auto left = parse_and();
    while (keyword("or")) {
      ++pos_;
      left = joined(Node::Kind::kOr, std::move(left), parse_and());
    }
    return left;
  }

  std::unique_ptr<Node> parse_and() {
    auto left = parse_not();
    while (keyword("and")) {
      ++pos_;
      left = joined(Node::Kind::kAnd, std::move(left), parse_not());
    }
    return left;
  }

  std::unique_ptr<Node> parse_not() {
    if (keyword("not")) {
      ++pos_;
      return joined(Node::Kind::kNot, parse_not(), nullptr);
    }
    if (peek().kind == Token::Kind::kOpen) {
      ++pos_;
      auto inner = parse_or();
      if (peek().kind != Token::Kind::kClose) fail("')'");
      ++pos_;
      return inner;
    }
    return parse_comparison();
  }

  double number() {
    const Token& t = peek();
    double v = 0;
    const char* end = t.text.data() + t.text.size();
    const char* begin = t.text.data() + (t.text[0] == '+' ? 1 : 0);
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (t.kind != Token::Kind::kNumber || ec != std::errc() || ptr != end || !std::isfinite(v))
      fail("a finite number");
    ++pos_;
    return v;
  }

  std::string field() {
    const Token& t = peek();
    if (t.kind != Token::Kind::kName || t.text == "and" || t.text == "or" || t.text == "not")
      fail("a field name");
    ++pos_;
    fields.insert(t.text);
    return t.text;
  }

  std::string op() {
    if (peek().kind != Token::Kind::kOperator) fail("one of < <= > >= == !=");
    return tokens_[pos_++].text;
  }

  std::unique_ptr<Node> parse_comparison() {
    auto node = std::make_unique<Node>();
    if (peek().kind == Token::Kind::kNumber) {  // 0.002 < metric: the same as metric > 0.002
      node->number = number();
      const std::string o = op();
      static const std::map<std::string, std::string> mirrored = {
          {"<", ">"}, {"<=", ">="}, {">", "<"}, {">=", "<="}, {"==", "=="}, {"!=", "!="}};
      node->op = mirrored.at(o);
      node->field = field();
    } else {
      node->field = field();
      node->op = op();
      node->number = number();
    }
    return node;
  }

  std::string text_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
};

bool compare(float v, const std::string& op, float number) {
  if (op == "<") return v < number;
  if (op == "<=") return v <= number;
  if (op == ">") return v > number;
  if (op == ">=") return v >= number;
  if (op == "==") return v == number;
  return v != number;
}

void evaluate_node(const Node& node, const std::map<std::string, std::span<const float>>& columns,
                   std::vector<std::uint8_t>& out) {
  const std::size_t n = out.size();
  if (node.kind == Node::Kind::kCompare) {
    const std::span<const float> values = columns.at(node.field);
    const auto number = static_cast<float>(node.number);
    for (std::size_t i = 0; i < n; ++i) out[i] = compare(values[i], node.op, number);
    return;
  }
  evaluate_node(*node.left, columns, out);
  if (node.kind == Node::Kind::kNot) {
    for (auto& v : out) v = !v;
    return;
  }
  std::vector<std::uint8_t> right(n);
  evaluate_node(*node.right, columns, right);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = node.kind == Node::Kind::kAnd ? (out[i] && right[i]) : (out[i] || right[i]);
}

}  // namespace

DatapointFilter::DatapointFilter(const std::string& expression) {
  Parser parser(expression);
  root_ = parser.parse();
  fields_.assign(parser.fields.begin(), parser.fields.end());
}

DatapointFilter::~DatapointFilter() = default;
DatapointFilter::DatapointFilter(DatapointFilter&&) noexcept = default;
DatapointFilter& DatapointFilter::operator=(DatapointFilter&&) noexcept = default;

std::vector<std::uint8_t> DatapointFilter::evaluate(
    const std::map<std::string, std::span<const float>>& columns) const {
  std::size_t n = 0;
  for (const std::string& f : fields_) {
    const auto found = columns.find(f);
    GS_CHECK(found != columns.end(), "every field of the filter is given");
    if (f == fields_.front()) n = found->second.size();
    GS_CHECK(found->second.size() == n, "the columns have one length");
  }
  std::vector<std::uint8_t> out(n);
  evaluate_node(*root_, columns, out);
  return out;
}

}  // namespace graspscope::sessions
