#include "src/io/solution_cache.h"

#include "src/io/file_util.h"
#include "src/solver/expression.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace synth {
namespace {

namespace fs = std::filesystem;

std::uint64_t Bits(double value) { return std::bit_cast<std::uint64_t>(value); }

SolutionCacheEntry MadeUpEntry() {
  SolutionCacheEntry entry;
  entry.command = "fourbar";
  entry.identity = "0123456789abcdef";
  entry.parameters.resize(3);
  entry.parameters << Complex(0.1, -2.5), Complex(1.0 / 3.0, 1e-300), Complex(-0.0, 7e22);
  for (int c = 0; c < 4; ++c) {
    VectorXc x(2);
    x << Complex(c + 0.125, -1.0 / (c + 3.0)), Complex(std::exp(c + 0.5), 0.0);
    entry.representatives.push_back(x);
  }
  entry.points = 8;
  return entry;
}

void ExpectSameVector(const VectorXc& a, const VectorXc& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(Bits(a[i].real()), Bits(b[i].real())) << i;
    EXPECT_EQ(Bits(a[i].imag()), Bits(b[i].imag())) << i;
  }
}

void ExpectSameEntry(const SolutionCacheEntry& a, const SolutionCacheEntry& b) {
  EXPECT_EQ(a.command, b.command);
  EXPECT_EQ(a.identity, b.identity);
  EXPECT_EQ(a.points, b.points);
  ExpectSameVector(a.parameters, b.parameters);
  ASSERT_EQ(a.representatives.size(), b.representatives.size());
  for (std::size_t c = 0; c < a.representatives.size(); ++c) {
    ExpectSameVector(a.representatives[c], b.representatives[c]);
  }
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("synth_solution_cache_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Sets an environment variable for the scope of the object and restores it afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(SolutionCache, RoundTripsEveryNumberBitForBit) {
  const SolutionCacheEntry entry = MadeUpEntry();
  const std::string text = FormatSolutionCache(entry);
  const Expected<SolutionCacheEntry> parsed = ParseSolutionCache(text, "cache.txt");
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  ExpectSameEntry(entry, *parsed);
  EXPECT_EQ(FormatSolutionCache(*parsed), text);
}

TEST(SolutionCache, WritesAndReadsAFileCreatingTheDirectory) {
  const fs::path dir = TempDir("write");
  const std::string path = SolutionCachePath((dir / "a" / "b").string(), "watt1", "00ff");
  EXPECT_EQ(fs::path(path).filename(), "watt1-00ff.txt");
  std::string error;
  ASSERT_TRUE(WriteSolutionCache(path, MadeUpEntry(), &error)) << error;
  const Expected<SolutionCacheEntry> read = ReadSolutionCache(path);
  ASSERT_TRUE(read.has_value()) << ToString(read.error());
  ExpectSameEntry(MadeUpEntry(), *read);
  fs::remove_all(dir);
}

TEST(SolutionCache, AcceptsCrlfLineEnds) {
  std::string text;
  for (const char c : FormatSolutionCache(MadeUpEntry())) {
    if (c == '\n') text += '\r';
    text += c;
  }
  const Expected<SolutionCacheEntry> parsed = ParseSolutionCache(text, "cache.txt");
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  ExpectSameEntry(MadeUpEntry(), *parsed);
}

TEST(SolutionCache, RejectsAChangedNumberByItsChecksum) {
  std::string text = FormatSolutionCache(MadeUpEntry());
  const std::size_t at = text.find("0.125");
  ASSERT_NE(at, std::string::npos);
  text[at + 2] = '7';
  const Expected<SolutionCacheEntry> parsed = ParseSolutionCache(text, "cache.txt");
  ASSERT_FALSE(parsed.has_value());
  const Error& e = parsed.error().front();
  EXPECT_EQ(e.file, "cache.txt");
  EXPECT_EQ(e.key, "checksum");
  EXPECT_NE(e.message.find("checksum mismatch"), std::string::npos) << e.message;
}

TEST(SolutionCache, RejectsEveryTruncationWithAClearError) {
  const std::string text = FormatSolutionCache(MadeUpEntry());
  for (std::size_t cut = 0; cut + 1 < text.size(); ++cut) {
    const Expected<SolutionCacheEntry> parsed =
        ParseSolutionCache(std::string_view(text).substr(0, cut), "cache.txt");
    ASSERT_FALSE(parsed.has_value()) << "cut at " << cut;
    EXPECT_FALSE(parsed.error().front().message.empty());
  }
}

TEST(SolutionCache, RejectsGarbageNamingLineAndSection) {
  const Expected<SolutionCacheEntry> other = ParseSolutionCache("hello\n", "x.txt");
  ASSERT_FALSE(other.has_value());
  EXPECT_EQ(other.error().front().line, 1);
  EXPECT_NE(other.error().front().message.find("not a synth solution cache"), std::string::npos);

  std::string text = FormatSolutionCache(MadeUpEntry());
  const std::size_t at = text.find("representatives 4 2");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "representatives 4 x");
  const Expected<SolutionCacheEntry> parsed = ParseSolutionCache(text, "x.txt");
  ASSERT_FALSE(parsed.has_value());
  const Error& e = parsed.error().front();
  EXPECT_EQ(e.key, "representatives");
  EXPECT_EQ(e.line, 9);  // header, command, identity, points, parameters + 3 lines
  EXPECT_EQ(e.column, 19);
  EXPECT_NE(e.message.find("'x'"), std::string::npos) << e.message;

  std::string version = FormatSolutionCache(MadeUpEntry());
  version.replace(0, std::string("synth-solution-cache 1").size(), "synth-solution-cache 9");
  const Expected<SolutionCacheEntry> future = ParseSolutionCache(version, "x.txt");
  ASSERT_FALSE(future.has_value());
  EXPECT_NE(future.error().front().message.find("unsupported cache version 9"), std::string::npos);
}

TEST(SolutionCache, ChoosesTheDirectoryByTheXdgRule) {
  {
    const ScopedEnv xdg("XDG_CACHE_HOME", "/tmp/xdg-cache");
    const ScopedEnv home("HOME", "/home/someone");
    EXPECT_EQ(SolutionCacheDirectory("my/cache"), "my/cache");
    EXPECT_EQ(SolutionCacheDirectory(""), "/tmp/xdg-cache/synth");
  }
  {
    const ScopedEnv xdg("XDG_CACHE_HOME", nullptr);
    const ScopedEnv home("HOME", "/home/someone");
    EXPECT_EQ(SolutionCacheDirectory(""), "/home/someone/.cache/synth");
  }
  {
    // A relative XDG_CACHE_HOME is invalid by the specification and ignored.
    const ScopedEnv xdg("XDG_CACHE_HOME", "relative/cache");
    const ScopedEnv home("HOME", "/home/someone");
    EXPECT_EQ(SolutionCacheDirectory(""), "/home/someone/.cache/synth");
  }
  {
    const ScopedEnv xdg("XDG_CACHE_HOME", "");
    const ScopedEnv home("HOME", nullptr);
    EXPECT_EQ(SolutionCacheDirectory(""), "");
    EXPECT_EQ(SolutionCacheDirectory("given"), "given");
  }
}

TEST(SolutionCache, IdentityDistinguishesSystemsAndIsStable) {
  auto make = [](const char* equation) {
    PolynomialSystem system;
    system.variables = {"x"};
    system.parameters = {"a"};
    system.equations = {
        ParseExpression(equation, system.variables, system.parameters, *system.pool).value()};
    return system;
  };
  const std::string first = SystemIdentity(make("x^2 - a"), {});
  EXPECT_EQ(first.size(), 16u);
  EXPECT_EQ(SystemIdentity(make("x^2 - a"), {}), first);
  EXPECT_NE(SystemIdentity(make("x^3 - a"), {}), first);
  PolynomialSystem with_symmetry = make("x^2 - a");
  SymmetryMap negate;
  negate.images = {with_symmetry.pool->Neg(with_symmetry.pool->Variable(0))};
  EXPECT_NE(SystemIdentity(with_symmetry, {negate}), first);
}

}  // namespace
}  // namespace synth
