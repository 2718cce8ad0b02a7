// Solution messages are written without the printf family (message_format.h) and must be the
// bytes vsnprintf writes: random conversions of every supported kind, values at the edges of
// their types, every truncation point, and the formats outside the set.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "ftalloc/status.h"
#include "message_format.h"

namespace ftalloc {
namespace {

std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* format, ...) {
  char text[512];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return text;
}

std::string Ours(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Ours(const char* format, ...) {
  char text[512] = "";
  std::va_list args;
  va_start(args, format);
  message_format::Appender(text, sizeof text).Formatted(format, args);
  va_end(args);
  return text;
}

// Both writers on one format and its arguments, reported with the format when they differ.
#define EXPECT_SAME_TEXT(...) EXPECT_EQ(Ours(__VA_ARGS__), Printf(__VA_ARGS__)) << #__VA_ARGS__

// A double from every part of the range: ordinary, tiny, huge, integral, ties, non-finite.
double RandomDouble(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-320, 308);
  switch (random() % 8) {
    case 0: return unit(random);
    case 1: return unit(random) * std::pow(10.0, decade(random));
    case 2: return std::round(unit(random) * 1e7);
    case 3: return (std::floor(unit(random) * 1e4) + 0.5) / 1e4;  // a rounding tie at 4 digits
    case 4: return std::ldexp(unit(random), static_cast<int>(random() % 2100) - 1074);
    case 5: return random() % 2 ? HUGE_VAL : -HUGE_VAL;
    case 6: return std::copysign(std::nan(""), unit(random));
    default: return random() % 2 ? 0.0 : -0.0;
  }
}

TEST(MessageFormat, EveryConversionWritesPrintfsBytes) {
  std::mt19937_64 random(20261225);
  for (int k = 0; k < 100000; ++k) {
    const double x = RandomDouble(random);
    const int precision = static_cast<int>(random() % 20) - 2;  // negative: as if omitted
    const long long wide = static_cast<long long>(random());
    const int narrow = static_cast<int>(random());
    EXPECT_SAME_TEXT("[%g]", x);
    EXPECT_SAME_TEXT("[%.*g|%lg]", precision, x, x);
    EXPECT_SAME_TEXT("%.4g %.2g %.3g %.17g %.0g", x, x, x, x, x);
    EXPECT_SAME_TEXT("%d %i %u %ld %lu", narrow, narrow, static_cast<unsigned>(narrow), static_cast<long>(narrow),
                     static_cast<unsigned long>(wide));
    EXPECT_SAME_TEXT("%lld %llu %zu %zd", wide, static_cast<unsigned long long>(wide),
                     static_cast<std::size_t>(wide), static_cast<std::ptrdiff_t>(wide));
    EXPECT_SAME_TEXT("%hhd %hhu %hd %hu", narrow, narrow, narrow, narrow);
    EXPECT_SAME_TEXT("%.*d|%.3u|%.0d|%.0d", precision, narrow, static_cast<unsigned>(narrow), 0, narrow % 3);
    EXPECT_SAME_TEXT("%c%s%.*s%%", static_cast<char>('!' + k % 90), "tau", precision, "actuator");
    if (HasFailure()) return;
  }
}

TEST(MessageFormat, ExactTiesRoundToEvenAndDecadesTurnOver) {
  // Binary fractions are exact ties at some precision: 0.125 is 0.12 at two digits, 2.5 is 2.
  for (int numerator = 1; numerator < 4096; numerator += 2) {
    for (int shift : {1, 2, 3, 7, 12, 30}) {
      const double tie = std::ldexp(numerator, -shift) * (numerator % 3 == 0 ? 1e3 : 1.0);
      EXPECT_SAME_TEXT("%.1g %.2g %.3g %.4g %.6g %.17g", tie, tie, tie, tie, tie, tie);
    }
  }
  // Powers of ten and their neighbours: the exponent estimate, its fix-ups and 9…9 carrying.
  for (int decade = -323; decade <= 308; ++decade) {
    const double power = std::pow(10.0, decade);
    for (double x : {power, std::nextafter(power, 0.0), std::nextafter(power, HUGE_VAL), power * 0.99999995}) {
      EXPECT_SAME_TEXT("%g %.1g %.2g %.9g %.17g %.40g", x, x, x, x, x, x);
    }
  }
  const double extremes[] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::epsilon()};
  for (double x : extremes) EXPECT_SAME_TEXT("%g %.17g %.99g", x, x, x);
}

TEST(MessageFormat, TheEdgesOfEveryIntegerType) {
  using std::numeric_limits;
  EXPECT_SAME_TEXT("%d %d %ld %ld %lld %lld", numeric_limits<int>::min(), numeric_limits<int>::max(),
                   numeric_limits<long>::min(), numeric_limits<long>::max(), numeric_limits<long long>::min(),
                   numeric_limits<long long>::max());
  EXPECT_SAME_TEXT("%u %lu %llu %zu", ~0u, ~0ul, ~0ull, ~std::size_t{0});
  EXPECT_SAME_TEXT("%hhd %hd %hhu %hu", 200, 40000, -1, -1);
}

TEST(MessageFormat, TruncatesAtEveryCapacityAsVsnprintf) {
  const char* format = "step %.4g of %d axes: %s (%zu)";
  for (std::size_t capacity = 1; capacity <= 48; ++capacity) {
    char ours[64];
    char theirs[64];
    std::memset(ours, 'x', sizeof ours);
    std::memset(theirs, 'x', sizeof theirs);
    ours[0] = '\0';
    std::snprintf(theirs, capacity, format, 0.123456, 6, "rank lost", std::size_t{16});
    std::va_list unused;
    auto write = [&](const char* f, ...) {
      va_start(unused, f);
      message_format::Appender(ours, capacity).Formatted(f, unused);
      va_end(unused);
    };
    write(format, 0.123456, 6, "rank lost", std::size_t{16});
    ASSERT_EQ(std::string(ours), std::string(theirs)) << "capacity " << capacity;
    ASSERT_EQ(ours[capacity], 'x') << "wrote past capacity " << capacity;
  }
}

TEST(MessageFormat, AConversionOutsideTheSetEndsTheFormatting) {
  // A width, a flag, %f or %x would be written wrongly: the rest is copied, no argument read.
  EXPECT_EQ(Ours("a %d b %5d %s", 1, 2, "never read"), "a 1 b %5d %s");
  EXPECT_EQ(Ours("%f then %d", 1.0, 2), "%f then %d");
  EXPECT_EQ(Ours("%x", 255u), "%x");
  EXPECT_EQ(Ours("%.100g", 0.1), "%.100g");  // precision above 99
  std::string (*unchecked)(const char*, ...) = &Ours;  // a format the compiler would reject
  EXPECT_EQ(unchecked("trailing %"), "trailing %");
}

TEST(MessageFormat, SolutionMessagesAppendAndRestart) {
  Solution solution;
  solution.SetMessage("%d actuator(s) %s", 3, "failed");
  solution.AppendMessage("; tau[%ld] clamped to %.3g", 2L, 1.5e300);
  EXPECT_EQ(solution.message(), Printf("%d actuator(s) %s; tau[%ld] clamped to %.3g", 3, "failed", 2L, 1.5e300));
  solution.SetMessage("%s", "again");
  EXPECT_EQ(solution.message(), "again");
}

}  // namespace
}  // namespace ftalloc
