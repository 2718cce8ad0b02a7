#include "decimal_digits.h"

#include <cstdint>
#include <cstring>

namespace ftalloc::message_format {

namespace {

// A non-negative integer below 2^1280 in 32-bit words, least significant first. The largest
// the digit loop forms is ≈ 10·2^1076 (2^53 · 10^308 over 2^1075 for the smallest normals).
class BigInteger {
 public:
  explicit BigInteger(std::uint64_t value) {
    words_[0] = static_cast<std::uint32_t>(value);
    words_[1] = static_cast<std::uint32_t>(value >> 32);
    size_ = words_[1] != 0 ? 2 : words_[0] != 0 ? 1 : 0;
  }

  void MultiplyBy(std::uint32_t factor) {
    std::uint64_t carry = 0;
    for (int i = 0; i < size_; ++i) {
      const std::uint64_t product = std::uint64_t{words_[i]} * factor + carry;
      words_[i] = static_cast<std::uint32_t>(product);
      carry = product >> 32;
    }
    if (carry != 0) words_[size_++] = static_cast<std::uint32_t>(carry);
  }

  void MultiplyByPowerOfTen(int exponent) {
    for (; exponent >= 9; exponent -= 9) MultiplyBy(1000000000u);
    static constexpr std::uint32_t kSmall[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
    MultiplyBy(kSmall[exponent]);
  }

  void ShiftLeft(int bits) {
    const int whole = bits / 32;
    const int part = bits % 32;
    if (part != 0) {
      std::uint32_t carry = 0;
      for (int i = 0; i < size_; ++i) {
        const std::uint32_t word = words_[i];
        words_[i] = (word << part) | carry;
        carry = word >> (32 - part);
      }
      if (carry != 0) words_[size_++] = carry;
    }
    if (whole != 0 && size_ != 0) {
      std::memmove(words_ + whole, words_, sizeof(std::uint32_t) * static_cast<unsigned>(size_));
      std::memset(words_, 0, sizeof(std::uint32_t) * static_cast<unsigned>(whole));
      size_ += whole;
    }
  }

  // −1, 0, 1 as *this <, =, > other.
  int Compare(const BigInteger& other) const {
    if (size_ != other.size_) return size_ < other.size_ ? -1 : 1;
    for (int i = size_ - 1; i >= 0; --i) {
      if (words_[i] != other.words_[i]) return words_[i] < other.words_[i] ? -1 : 1;
    }
    return 0;
  }

  void Subtract(const BigInteger& other) {  // *this ≥ other
    std::int64_t borrow = 0;
    for (int i = 0; i < size_; ++i) {
      std::int64_t difference = std::int64_t{words_[i]} - borrow - (i < other.size_ ? other.words_[i] : 0);
      borrow = difference < 0 ? 1 : 0;
      words_[i] = static_cast<std::uint32_t>(difference + (borrow << 32));
    }
    while (size_ > 0 && words_[size_ - 1] == 0) --size_;
  }

 private:
  std::uint32_t words_[40] = {};
  int size_ = 0;
};

// The next digit of r/s < 10: floor(r/s), leaving r mod s in r.
char NextDigit(BigInteger& r, const BigInteger& s) {
  char digit = '0';
  while (r.Compare(s) >= 0) {
    r.Subtract(s);
    ++digit;
  }
  return digit;
}

// Adds one unit in the last place to digits[0, count); true when 9…9 carried out to 10…0.
bool RoundUp(char* digits, int count) {
  for (int i = count - 1; i >= 0; --i) {
    if (digits[i] != '9') {
      ++digits[i];
      return false;
    }
    digits[i] = '0';
  }
  digits[0] = '1';
  return true;
}

}  // namespace

int RoundedDigits(double value, int count, char* digits) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t hidden_bit = biased != 0 ? std::uint64_t{1} << 52 : 0;  // 0: subnormal
  const std::uint64_t mantissa = (bits & ((std::uint64_t{1} << 52) - 1)) | hidden_bit;
  const int binary_exponent = (biased != 0 ? biased : 1) - 1075;  // |value| = mantissa · 2^binary_exponent
  // r/s = |value| / 10^k, scaled into [0.1, 1) by k = ⌈log10 |value|⌉ (an estimate, then fixed).
  int leading_bit = 63;
  while (((mantissa >> leading_bit) & 1) == 0) --leading_bit;
  int k = ((binary_exponent + leading_bit + 1) * 78913) >> 18;  // ≈ ⌊(e2)·log10 2⌋, e2 = bits above 1
  BigInteger r(mantissa);
  BigInteger s(1);
  if (binary_exponent >= 0) {
    r.ShiftLeft(binary_exponent);
  } else {
    s.ShiftLeft(-binary_exponent);
  }
  if (k >= 0) {
    s.MultiplyByPowerOfTen(k);
  } else {
    r.MultiplyByPowerOfTen(-k);
  }
  while (r.Compare(s) >= 0) {  // r/s ≥ 1: the estimate was low
    s.MultiplyBy(10);
    ++k;
  }
  for (;;) {  // r/s < 0.1: the estimate was high
    BigInteger ten_r = r;
    ten_r.MultiplyBy(10);
    if (ten_r.Compare(s) >= 0) break;
    r = ten_r;
    --k;
  }
  for (int i = 0; i < count; ++i) {
    r.MultiplyBy(10);
    digits[i] = NextDigit(r, s);
  }
  r.ShiftLeft(1);  // the rest against one half: 2r ⋛ s
  const int half = r.Compare(s);
  const bool odd = ((digits[count - 1] - '0') & 1) != 0;
  int exponent = k - 1;
  if ((half > 0 || (half == 0 && odd)) && RoundUp(digits, count)) ++exponent;
  return exponent;
}

}  // namespace ftalloc::message_format
