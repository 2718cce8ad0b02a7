#include "message_format.h"

#include "decimal_digits.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <type_traits>

namespace ftalloc::message_format {

namespace {

// printf's "%.<precision>g" for 1e-4 ≤ |value| < 1 and precision ≤ 6 (the shortened
// pseudo-inverses' step fractions, every cycle) in ~40 instructions, without the big integers
// of RoundedDigits. Returns the length written to `out` (≥ 12 bytes), or 0 outside that range
// or within 1e-6 of a rounding tie.
// Exact: p = |value|·10^(P−1−X), X = ⌊log10 |value|⌋, has < 1e-9 error, so rounding p gives
// printf's P digits unless p is that close to a tie; %g writes them fixed (−4 ≤ X < P).
std::size_t FormatSmallGeneral(double value, int precision, char* out) {
  const double a = std::abs(value);
  if (!(precision >= 1 && precision <= 6 && a >= 1e-4 && a < 1.0)) return 0;
  static constexpr double kPower[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10};
  static constexpr long kIntegerPower[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
  int exponent = a >= 0.1 ? -1 : a >= 0.01 ? -2 : a >= 0.001 ? -3 : -4;  // X
  const double p = a * kPower[precision - 1 - exponent];
  const double whole = std::floor(p);
  const double fraction = p - whole;  // exact: p < 1e6
  if (std::abs(fraction - 0.5) < 1e-6) return 0;
  long digits = static_cast<long>(whole) + (fraction > 0.5 ? 1 : 0);
  if (digits < kIntegerPower[precision - 1] || digits > kIntegerPower[precision]) return 0;  // cannot happen
  if (digits == kIntegerPower[precision]) {  // rounded up to the next power of ten
    digits = kIntegerPower[precision - 1];
    ++exponent;
  }
  std::size_t length = 0;
  if (std::signbit(value)) out[length++] = '-';
  if (exponent == 0) {  // |value| rounded to 1: "1.000…" without its zeros
    out[length++] = '1';
    return length;
  }
  out[length++] = '0';
  out[length++] = '.';
  for (int k = 0; k < -exponent - 1; ++k) out[length++] = '0';
  char significant[8];
  for (int k = precision - 1; k >= 0; --k) {
    significant[k] = static_cast<char>('0' + digits % 10);
    digits /= 10;
  }
  int kept = precision;
  while (kept > 0 && significant[kept - 1] == '0') --kept;  // %g drops trailing zeros
  for (int k = 0; k < kept; ++k) out[length++] = significant[k];
  return length;
}

constexpr int kMaxPrecision = 99;

// printf's "%.<precision>g": the digits of RoundedDigits, in style f when −4 ≤ X < P (with
// P − 1 − X decimals) and in style e otherwise, trailing zeros and a bare point dropped.
std::size_t FormatGeneral(double value, int precision, char* out) {
  std::size_t length = 0;
  if (std::signbit(value)) out[length++] = '-';
  if (std::isnan(value) || std::isinf(value) || value == 0.0) {
    const char* word = std::isnan(value) ? "nan" : std::isinf(value) ? "inf" : "0";
    for (; *word != '\0'; ++word) out[length++] = *word;
    return length;
  }
  char digits[kMaxPrecision];
  const int exponent = RoundedDigits(value, precision, digits);
  int kept = precision;
  while (kept > 1 && digits[kept - 1] == '0') --kept;
  const bool fixed = exponent >= -4 && exponent < precision;
  const int whole = fixed ? std::max(exponent + 1, 0) : 1;  // digits before the point
  if (fixed && exponent < 0) {
    out[length++] = '0';
  }
  for (int i = 0; i < whole; ++i) out[length++] = i < kept ? digits[i] : '0';
  if (kept > whole) {
    out[length++] = '.';
    if (fixed) {
      for (int i = exponent + 1; i < 0; ++i) out[length++] = '0';
    }
    for (int i = whole; i < kept; ++i) out[length++] = digits[i];
  }
  if (!fixed) {
    out[length++] = 'e';
    out[length++] = exponent < 0 ? '-' : '+';
    const int magnitude = exponent < 0 ? -exponent : exponent;
    if (magnitude >= 100) out[length++] = static_cast<char>('0' + magnitude / 100);
    out[length++] = static_cast<char>('0' + magnitude / 10 % 10);
    out[length++] = static_cast<char>('0' + magnitude % 10);
  }
  return length;
}

// One conversion specification after its '%': ".N" or ".*", a length modifier, the conversion.
struct Specification {
  int precision = -1;  // −1: none given
  enum class Length { kDefault, kChar, kShort, kLong, kLongLong, kSize } length = Length::kDefault;
  char conversion = '\0';
  const char* end = nullptr;  // the character after the conversion
  bool supported = false;
};

Specification::Length ParseLength(const char*& p) {
  using Length = Specification::Length;
  if (p[0] == 'h' && p[1] == 'h') return p += 2, Length::kChar;
  if (p[0] == 'l' && p[1] == 'l') return p += 2, Length::kLongLong;
  if (p[0] == 'h') return ++p, Length::kShort;
  if (p[0] == 'l') return ++p, Length::kLong;
  if (p[0] == 'z') return ++p, Length::kSize;
  return Length::kDefault;
}

// `p` follows the '%'. A ".*" precision is read from `args`.
Specification Parse(const char* p, std::va_list* args) {
  Specification spec;
  if (*p == '.') {
    ++p;
    if (*p == '*') {
      const int given = va_arg(*args, int);
      spec.precision = given < 0 ? -1 : given;  // negative: as if omitted
      ++p;
    } else {
      spec.precision = 0;
      while (*p >= '0' && *p <= '9' && spec.precision <= kMaxPrecision) {
        spec.precision = spec.precision * 10 + (*p++ - '0');
      }
    }
  }
  spec.length = ParseLength(p);
  spec.conversion = *p;
  spec.end = *p == '\0' ? p : p + 1;
  const bool plain = spec.length == Specification::Length::kDefault;
  switch (spec.conversion) {
    case 'd': case 'i': case 'u': spec.supported = true; break;
    case 's': case 'c': case '%': spec.supported = plain; break;
    case 'g': spec.supported = plain || spec.length == Specification::Length::kLong; break;
    default: break;
  }
  spec.supported = spec.supported && spec.precision <= kMaxPrecision;
  return spec;
}

long long SignedArgument(Specification::Length length, std::va_list* args) {
  using Length = Specification::Length;
  switch (length) {
    case Length::kChar: return static_cast<signed char>(va_arg(*args, int));
    case Length::kShort: return static_cast<short>(va_arg(*args, int));
    case Length::kLong: return va_arg(*args, long);
    case Length::kLongLong: return va_arg(*args, long long);
    case Length::kSize: return va_arg(*args, std::make_signed_t<std::size_t>);
    case Length::kDefault: break;
  }
  return va_arg(*args, int);
}

unsigned long long UnsignedArgument(Specification::Length length, std::va_list* args) {
  using Length = Specification::Length;
  switch (length) {
    case Length::kChar: return static_cast<unsigned char>(va_arg(*args, unsigned));
    case Length::kShort: return static_cast<unsigned short>(va_arg(*args, unsigned));
    case Length::kLong: return va_arg(*args, unsigned long);
    case Length::kLongLong: return va_arg(*args, unsigned long long);
    case Length::kSize: return va_arg(*args, std::size_t);
    case Length::kDefault: break;
  }
  return va_arg(*args, unsigned);
}

// n /= 10, returning n % 10, by long division in base 2¹⁶ with 32-bit operations only: a
// 64-bit division links libgcc's __udivmoddi4 (0.7 KB) on a 32-bit core.
unsigned DivideByTen(unsigned long long& n) {
  const std::uint32_t high = static_cast<std::uint32_t>(n >> 32);
  const std::uint32_t low = static_cast<std::uint32_t>(n);
  const std::uint32_t middle = (high % 10) << 16 | low >> 16;  // < 10·2¹⁶
  const std::uint32_t bottom = (middle % 10) << 16 | (low & 0xFFFF);
  n = static_cast<unsigned long long>(high / 10) << 32 | (middle / 10) << 16 | bottom / 10;
  return bottom % 10;
}

// The digits of |magnitude| with printf's integer precision: at least `precision` digits,
// none for a zero at precision 0.
void AppendDigits(Appender& out, bool negative, unsigned long long magnitude, int precision) {
  char digits[20];  // 2⁶⁴ − 1 has 20
  char* first = std::end(digits);
  if (precision != 0 || magnitude != 0) {
    do {
      *--first = static_cast<char>('0' + DivideByTen(magnitude));
    } while (magnitude != 0);
  }
  const std::size_t count = static_cast<std::size_t>(std::end(digits) - first);
  if (negative) out.Text("-");
  for (int pad = precision - static_cast<int>(count); pad > 0; --pad) out.Text("0");
  out.Text(std::string_view(first, count));
}

void AppendSigned(Appender& out, long long value, int precision) {
  const unsigned long long magnitude =
      value < 0 ? 0ull - static_cast<unsigned long long>(value) : static_cast<unsigned long long>(value);
  AppendDigits(out, value < 0, magnitude, precision);
}

void AppendString(Appender& out, const char* text, int precision) {
  if (text == nullptr) text = "(null)";
  std::size_t length = 0;  // at most `precision` characters: printf reads no further
  while (text[length] != '\0' && (precision < 0 || length < static_cast<std::size_t>(precision))) ++length;
  out.Text(std::string_view(text, length));
}

void AppendConversion(Appender& out, const Specification& spec, std::va_list* args) {
  switch (spec.conversion) {
    case 'd':
    case 'i': AppendSigned(out, SignedArgument(spec.length, args), spec.precision); break;
    case 'u': AppendDigits(out, false, UnsignedArgument(spec.length, args), spec.precision); break;
    case 's': AppendString(out, va_arg(*args, const char*), spec.precision); break;
    case 'c': {
      const char c = static_cast<char>(va_arg(*args, int));
      out.Text(std::string_view(&c, 1));
      break;
    }
    case 'g': out.General(va_arg(*args, double), spec.precision < 0 ? 6 : spec.precision); break;
    default: out.Text("%"); break;
  }
}

}  // namespace

Appender::Appender(char* buffer, std::size_t capacity) noexcept
    : buffer_(buffer), capacity_(capacity), length_(std::strlen(buffer)) {}

void Appender::Text(std::string_view text) noexcept {
  if (length_ + 1 >= capacity_) return;
  const std::size_t count = std::min(text.size(), capacity_ - length_ - 1);
  std::memcpy(buffer_ + length_, text.data(), count);
  length_ += count;
  buffer_[length_] = '\0';
}

void Appender::Integer(long long value) noexcept { AppendSigned(*this, value, -1); }

void Appender::General(double value, int precision) noexcept {
  char text[kMaxPrecision + 16];  // P significant digits, sign, "0.000" and "e-308"
  precision = std::clamp(precision, 1, kMaxPrecision);  // printf: %.0g is %.1g
  std::size_t length = FormatSmallGeneral(value, precision, text);
  if (length == 0) length = FormatGeneral(value, precision, text);
  Text(std::string_view(text, length));
}

void Appender::Formatted(const char* format, std::va_list args) noexcept {
  std::va_list remaining;
  va_copy(remaining, args);  // a va_list the helpers can advance through a pointer on every ABI
  const char* p = format;
  while (*p != '\0') {
    const char* percent = std::strchr(p, '%');
    if (percent == nullptr) {
      Text(p);
      break;
    }
    Text(std::string_view(p, static_cast<std::size_t>(percent - p)));
    const Specification spec = Parse(percent + 1, &remaining);
    if (!spec.supported) {  // the rest as text: no argument is read with a type it may not have
      Text(percent);
      break;
    }
    AppendConversion(*this, spec, &remaining);
    p = spec.end;
  }
  va_end(remaining);
}

}  // namespace ftalloc::message_format
