// The instruction-set levels and the choice of a kernel's version (core/cpu_features.h).
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>

#include "facecap/core/cpu_features.h"
#include "facecap/core/error.h"
#include "scoped_env.h"

namespace facecap {
namespace {

constexpr std::array<CpuLevel, kCpuLevelCount> kLevels = {CpuLevel::baseline, CpuLevel::avx2, CpuLevel::avx512};

TEST(CpuFeatures, LevelsAreNamedBothWays) {
  for (CpuLevel level : kLevels) EXPECT_EQ(cpu_level_from_string(to_string(level)), level) << to_string(level);
  EXPECT_EQ(to_string(CpuLevel::avx512), "avx512");
  EXPECT_FALSE(cpu_level_from_string("avx3"));
  EXPECT_FALSE(cpu_level_from_string(""));
}

// The flags Linux lists for the CPU (/proc/cpuinfo), empty where there is no such file.
std::set<std::string> cpuinfo_flags() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line.substr(line.find(':') + 1));
    std::set<std::string> flags;
    for (std::string w; words >> w;) flags.insert(w);
    return flags;
  }
  return {};
}

// The probe against Linux's list of the CPU's flags, checked for what the kernels' compiler flags
// (-march=x86-64-v3, -v4) assume: a difference would run a version where it crashes, or leave one
// untested on a CPU that has it.
TEST(CpuFeatures, TheProbeAgreesWithTheKernelsListOfCpuFlags) {
  const std::set<std::string> flags = cpuinfo_flags();
  if (flags.empty()) GTEST_SKIP() << "no /proc/cpuinfo flags";
  auto has_all = [&](std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (!flags.count(n)) return false;
    return true;
  };
  // x86-64-v3 but LZCNT, which Linux lists as abm, or under a hypervisor sometimes not at all;
  // v4 adds AVX-512 F, BW, CD, DQ and VL.
  const bool v3 = has_all({"avx", "avx2", "fma", "bmi1", "bmi2", "f16c", "movbe", "xsave"});
  const bool v4 = v3 && has_all({"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"});
  EXPECT_TRUE(cpu_supports(CpuLevel::baseline));
  EXPECT_EQ(cpu_supports(CpuLevel::avx2), v3);
  EXPECT_EQ(cpu_supports(CpuLevel::avx512), v4);
}

TEST(CpuFeatures, TheWidestSupportedLevelIsTheCpusUnlessTheEnvironmentNarrowsIt) {
  const CpuLevel cpu = cpu_supports(CpuLevel::avx512) ? CpuLevel::avx512
                       : cpu_supports(CpuLevel::avx2) ? CpuLevel::avx2
                                                      : CpuLevel::baseline;
  {
    const ScopedEnv unset("FACECAP_CPU_LEVEL", "");
    EXPECT_EQ(widest_supported(), cpu);
  }
  {
    const ScopedEnv narrow("FACECAP_CPU_LEVEL", "baseline");
    EXPECT_EQ(widest_supported(), CpuLevel::baseline);
  }
  // Never wider than the CPU, whatever is asked.
  const ScopedEnv wide("FACECAP_CPU_LEVEL", "avx512");
  EXPECT_EQ(widest_supported(), cpu);
}

TEST(CpuFeatures, AnUnknownLevelInTheEnvironmentIsAUsageError) {
  const ScopedEnv bad("FACECAP_CPU_LEVEL", "sse9");
  try {
    widest_supported();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("FACECAP_CPU_LEVEL"), std::string::npos) << e.what();
  }
}

// A kernel's versions: the widest built one not wider than the level asked for.
TEST(CpuFeatures, TheWidestBuiltVersionNotWiderIsChosen) {
  static const int baseline = 0, avx512 = 2;
  const std::array<const int*, kCpuLevelCount> no_avx2 = {&baseline, nullptr, &avx512};
  EXPECT_EQ(widest_built(no_avx2, CpuLevel::baseline), &baseline);
  EXPECT_EQ(widest_built(no_avx2, CpuLevel::avx2), &baseline);
  EXPECT_EQ(widest_built(no_avx2, CpuLevel::avx512), &avx512);
}

}  // namespace
}  // namespace facecap
