#include "run_deflate.hpp"

#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

static_assert(std::endian::native == std::endian::little, "runs are found with word loads");

constexpr std::size_t kMinRun = 3, kMaxRun = 258;  // deflate's match lengths
constexpr int kMaxCodeBits = 15, kMaxCodeLengthBits = 7;
constexpr int kEndOfBlock = 256;
constexpr std::size_t kLiteralSymbols = 286, kDistanceSymbols = 30, kCodeLengthSymbols = 19;

// Deflate's length codes 257..285: the shortest length of each, and its extra bits.
constexpr std::array<int, 29> kLengthBase{3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                          15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                          67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<int, 29> kLengthExtra{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                           2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
// The order in which the code lengths of the code-length alphabet are sent.
constexpr std::array<int, 19> kCodeLengthOrder{16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                               11, 4,  12, 3, 13, 2, 14, 1, 15};

// A run length's code (index into the tables above), per length 0..258.
constexpr std::array<std::uint8_t, kMaxRun + 1> kLengthCode = [] {
  std::array<std::uint8_t, kMaxRun + 1> code{};
  for (std::size_t length = kMinRun; length <= kMaxRun; ++length) {
    int c = 28;
    while (kLengthBase[c] > static_cast<int>(length)) --c;
    code[length] = static_cast<std::uint8_t>(c);
  }
  return code;
}();

// How many bytes from data[i] on repeat the bytes `back` before them, at most kMaxRun.
std::size_t run_at(const unsigned char* data, std::size_t i, std::size_t size, std::size_t back) {
  const std::size_t limit = std::min(kMaxRun, size - i);
  std::size_t n = 0;
  for (; n + 8 <= limit; n += 8) {
    std::uint64_t here, before;
    std::memcpy(&here, data + i + n, 8);
    std::memcpy(&before, data + i + n - back, 8);
    if (const std::uint64_t diff = here ^ before) return n + std::countr_zero(diff) / 8;
  }
  while (n < limit && data[i + n] == data[i + n - back]) ++n;
  return n;
}

// Code lengths of at most max_bits for the symbols' frequencies (0 for unused symbols): Huffman's,
// cut to the limit where they are longer and then balanced into a complete code. The longest
// lengths go to the least frequent symbols.
std::vector<std::uint8_t> code_lengths(const std::vector<std::uint32_t>& freq, int max_bits) {
  std::vector<std::uint32_t> used;
  for (std::uint32_t s = 0; s < freq.size(); ++s)
    if (freq[s] > 0) used.push_back(s);
  std::vector<std::uint8_t> lengths(freq.size(), 0);
  if (used.size() == 1) lengths[used[0]] = 1;
  if (used.size() <= 1) return lengths;
  std::stable_sort(used.begin(), used.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return freq[a] < freq[b]; });

  // The two-queue Huffman construction: leaves in ascending frequency, then the merged nodes in
  // the order they are made (also ascending). Nodes 0..n-1 are leaves, n.. internal.
  const std::size_t n = used.size();
  std::vector<std::uint64_t> weight(2 * n - 1);
  std::vector<std::size_t> parent(2 * n - 1, 0);
  for (std::size_t i = 0; i < n; ++i) weight[i] = freq[used[i]];
  std::size_t next_leaf = 0, next_node = n;
  const auto take = [&](std::size_t made) {
    if (next_leaf < n && (next_node >= made || weight[next_leaf] <= weight[next_node]))
      return next_leaf++;
    return next_node++;
  };
  for (std::size_t made = n; made < 2 * n - 1; ++made) {
    const std::size_t a = take(made), b = take(made);
    weight[made] = weight[a] + weight[b];
    parent[a] = parent[b] = made;
  }
  std::vector<int> depth(2 * n - 1, 0);
  for (std::size_t i = 2 * n - 1; i-- > 0;)
    if (i != 2 * n - 2) depth[i] = depth[parent[i]] + 1;

  // Leaves per length, those deeper than the limit at the limit; then leaves moved down from the
  // deepest lengths under it until the code is not oversubscribed (Kraft sum at most 1), and up
  // from the deepest until it is complete (exactly 1). Kraft sums in units of 2^-max_bits.
  std::vector<std::uint64_t> count(max_bits + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++count[std::min(depth[i], max_bits)];
  const std::uint64_t full = std::uint64_t{1} << max_bits;
  std::uint64_t kraft = 0;
  for (int bits = 1; bits <= max_bits; ++bits) kraft += count[bits] << (max_bits - bits);
  while (kraft > full) {
    int bits = max_bits - 1;
    while (count[bits] == 0) --bits;
    --count[bits], ++count[bits + 1];
    kraft -= std::uint64_t{1} << (max_bits - bits - 1);
  }
  for (int bits = max_bits; kraft < full && bits >= 2;) {
    const std::uint64_t gain = std::uint64_t{1} << (max_bits - bits);
    if (count[bits] == 0 || kraft + gain > full) {
      --bits;
      continue;
    }
    --count[bits], ++count[bits - 1];
    kraft += gain;
  }
  GS_CHECK(kraft == full, "the code lengths make a complete code");
  std::size_t leaf = 0;
  for (int bits = max_bits; bits >= 1; --bits)
    for (std::size_t k = 0; k < count[bits]; ++k)
      lengths[used[leaf++]] = static_cast<std::uint8_t>(bits);
  return lengths;
}

// Canonical codes (RFC 1951 3.2.2) for the lengths, bit-reversed to be written LSB first.
std::vector<std::uint16_t> canonical_codes(const std::vector<std::uint8_t>& lengths) {
  std::array<std::uint32_t, kMaxCodeBits + 2> count{}, next{};
  for (const std::uint8_t l : lengths) ++count[l];
  count[0] = 0;
  for (int bits = 1; bits <= kMaxCodeBits; ++bits)
    next[bits] = (next[bits - 1] + count[bits - 1]) << 1;
  std::vector<std::uint16_t> codes(lengths.size(), 0);
  for (std::size_t s = 0; s < lengths.size(); ++s) {
    const int l = lengths[s];
    if (l == 0) continue;
    std::uint32_t code = next[l]++, reversed = 0;
    for (int b = 0; b < l; ++b, code >>= 1) reversed = (reversed << 1) | (code & 1);
    codes[s] = static_cast<std::uint16_t>(reversed);
  }
  return codes;
}

// Bits LSB first into a buffer sized by the caller for the worst case, plus 8 bytes: put() at
// most 57 bits between flushes, which write the whole bytes so far (8 bytes at once) without a
// branch.
class BitWriter {
 public:
  explicit BitWriter(unsigned char* out) : out_(out) {}
  void put(std::uint32_t bits, int count) {
    buffer_ |= std::uint64_t{bits} << filled_;
    filled_ += count;
  }
  void flush() {
    std::memcpy(out_, &buffer_, 8);
    out_ += filled_ >> 3;
    buffer_ >>= filled_ & ~7;
    filled_ &= 7;
  }
  unsigned char* finish() {  // the end of the bytes written, the last one padded with zeros
    flush();
    if (filled_ > 0) *out_++ = static_cast<unsigned char>(buffer_);
    return out_;
  }

 private:
  unsigned char* out_;
  std::uint64_t buffer_ = 0;
  int filled_ = 0;
};

// A token: a literal byte, or a run (bit 31) of length bits 0-8 from distance code bits 9-10.
constexpr std::uint32_t kRunFlag = 1u << 31;

}  // namespace

std::string run_deflate(const unsigned char* data, std::size_t size) {
  // Tokens and their frequencies: each place starts the longest run 1 or 3 back, if one of at
  // least kMinRun, and otherwise is a literal.
  std::vector<std::uint32_t> tokens;
  tokens.reserve(size / 8 + 16);
  std::vector<std::uint32_t> literal_freq(kLiteralSymbols, 0), distance_freq(kDistanceSymbols, 0);
  for (std::size_t i = 0; i < size;) {
    // (Most literals differ from both bytes at once: no word loads for them.)
    std::size_t run = i >= 1 && data[i] == data[i - 1] ? run_at(data, i, size, 1) : 0, back = 1;
    if (run < kMinRun && i >= 3 && data[i] == data[i - 3]) run = run_at(data, i, size, 3), back = 3;
    if (run >= kMinRun) {
      const std::uint32_t distance_code = back == 1 ? 0 : 2;
      tokens.push_back(kRunFlag | distance_code << 9 | static_cast<std::uint32_t>(run));
      ++literal_freq[257 + kLengthCode[run]];
      ++distance_freq[distance_code];
      i += run;
    } else {
      tokens.push_back(data[i]);
      ++literal_freq[data[i]];
      ++i;
    }
  }
  ++literal_freq[kEndOfBlock];
  // Complete codes need two symbols at least: distance codes 0 and 1 always have one.
  distance_freq[0] = std::max<std::uint32_t>(distance_freq[0], 1);
  distance_freq[1] = std::max<std::uint32_t>(distance_freq[1], 1);
  if (std::count_if(literal_freq.begin(), literal_freq.end(), [](auto f) { return f > 0; }) < 2)
    literal_freq[0] = std::max<std::uint32_t>(literal_freq[0], 1);

  const std::vector<std::uint8_t> literal_lengths = code_lengths(literal_freq, kMaxCodeBits);
  const std::vector<std::uint8_t> distance_lengths = code_lengths(distance_freq, kMaxCodeBits);
  const std::vector<std::uint16_t> literal_codes = canonical_codes(literal_lengths);
  const std::vector<std::uint16_t> distance_codes = canonical_codes(distance_lengths);
  std::size_t literal_count = kLiteralSymbols, distance_count = kDistanceSymbols;
  while (literal_lengths[literal_count - 1] == 0) --literal_count;
  while (distance_lengths[distance_count - 1] == 0) --distance_count;

  // The code lengths of both codes, sent as symbols 0-15 of the code-length code.
  std::vector<std::uint8_t> sent(literal_lengths.begin(), literal_lengths.begin() + literal_count);
  sent.insert(sent.end(), distance_lengths.begin(), distance_lengths.begin() + distance_count);
  std::vector<std::uint32_t> code_length_freq(kCodeLengthSymbols, 0);
  for (const std::uint8_t l : sent) ++code_length_freq[l];
  if (std::count_if(code_length_freq.begin(), code_length_freq.end(),
                    [](auto f) { return f > 0; }) < 2)
    ++code_length_freq[sent.front() == 0 ? 1 : 0];
  const std::vector<std::uint8_t> code_length_lengths =
      code_lengths(code_length_freq, kMaxCodeLengthBits);
  const std::vector<std::uint16_t> code_length_codes = canonical_codes(code_length_lengths);
  std::size_t code_length_count = kCodeLengthSymbols;
  while (code_length_count > 4 && code_length_lengths[kCodeLengthOrder[code_length_count - 1]] == 0)
    --code_length_count;

  // Each run length's code and extra bits, at most 15 + 5 of them.
  struct RunCode {
    std::uint32_t bits = 0;
    int count = 0;
  };
  std::array<RunCode, kMaxRun + 1> run_codes;
  for (std::size_t run = kMinRun; run <= kMaxRun; ++run) {
    const int c = kLengthCode[run];
    const int symbol = 257 + c;
    run_codes[run] = {literal_codes[symbol] | (static_cast<std::uint32_t>(run) - kLengthBase[c])
                                                  << literal_lengths[symbol],
                      literal_lengths[symbol] + kLengthExtra[c]};
  }

  // At most 15 + 5 + 15 bits for a token of three bytes or more, 15 for a literal byte; 8 more
  // bytes for the last flush.
  const std::size_t bound = 2 * size + 1024 + 8;
  const std::unique_ptr<unsigned char[]> out(new unsigned char[bound]);
  out[0] = 0x78;  // deflate, 32 KiB window
  out[1] = 0x01;  // no dictionary, fastest compression; (0x78 << 8 | 0x01) % 31 == 0
  BitWriter bits(out.get() + 2);
  bits.put(1, 1);  // the final block
  bits.put(2, 2);  // dynamic Huffman codes
  bits.put(static_cast<std::uint32_t>(literal_count - 257), 5);
  bits.put(static_cast<std::uint32_t>(distance_count - 1), 5);
  bits.put(static_cast<std::uint32_t>(code_length_count - 4), 4);
  bits.flush();
  for (std::size_t k = 0; k < code_length_count; ++k) {
    bits.put(code_length_lengths[kCodeLengthOrder[k]], 3);
    bits.flush();
  }
  for (const std::uint8_t l : sent) {
    bits.put(code_length_codes[l], code_length_lengths[l]);
    bits.flush();
  }
  for (const std::uint32_t t : tokens) {
    if (!(t & kRunFlag)) {
      bits.put(literal_codes[t], literal_lengths[t]);
    } else {
      const RunCode& code = run_codes[t & 0x1FF];
      bits.put(code.bits, code.count);
      const std::uint32_t d = (t >> 9) & 3;
      bits.put(distance_codes[d], distance_lengths[d]);
    }
    bits.flush();
  }
  bits.put(literal_codes[kEndOfBlock], literal_lengths[kEndOfBlock]);
  unsigned char* end = bits.finish();
  const std::uint32_t adler = libdeflate_adler32(1, data, size);
  for (int shift = 24; shift >= 0; shift -= 8) *end++ = static_cast<unsigned char>(adler >> shift);
  return std::string(reinterpret_cast<const char*>(out.get()), end - out.get());
}

}  // namespace graspscope::overlays
