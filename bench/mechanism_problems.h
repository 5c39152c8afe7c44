// The mechanism problems of the benchmarks: a shipped task file per problem, its family through
// the registry, and the random complex start pair of a seed (the runs are at that pair's
// parameters, not at the task).
#pragma once

#include "src/io/file_util.h"
#include "src/mechanisms/mechanism.h"
#include "src/solver/start_pair.h"
#include "src/solver/system.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace synth::bench {

struct MechanismProblem {
  PolynomialSystem system;
  std::vector<SymmetryMap> symmetries;
  StartPair start;
  std::int64_t known_classes = 0;
  bool count_is_known = true;  // false: known_classes is an estimate
};

// A shipped task file per problem, with its known (or estimated) number of classes. The
// family comes from the mechanism the task file names, through the registry; the run is at
// the random complex start pair's parameters, not at the task.
struct NamedProblem {
  const char* name;
  const char* task;
  std::int64_t known_classes;
  bool count_is_known;
};
// watt1-7b: the paper's count for seven poses, whose figure caption names pivot B as fixed
// (its table says A); without Ω every solution is its own class. watt1-7 has no known count:
// 17,400 is this project's estimate; watt1-8's 840,300 is the paper's estimate.
inline constexpr NamedProblem kProblems[] = {
    {"alt", "tasks/alt-nine-points.yaml", 1442, true},
    {"watt1-6", "tasks/watt1-six-poses.yaml", 5754, true},
    {"watt1-7", "tasks/watt1-seven-poses.yaml", 17400, false},
    {"watt1-7b", "tasks/watt1-seven-poses-b.yaml", 198614, true},
    {"watt1-8", "tasks/watt1-eight-poses.yaml", 840300, false}};

inline bool MakeMechanismProblem(const std::string& name, std::uint64_t seed,
                                 MechanismProblem* problem) {
  for (const NamedProblem& named : kProblems) {
    if (name != named.name) continue;
    const std::string path = std::string(SYNTH_SOURCE_DIR) + "/" + named.task;
    const Expected<std::string> text = ReadTextFile(path);
    if (!text) return std::fprintf(stderr, "%s\n", ToString(text.error()).c_str()), false;
    const YAML::Node root = YAML::Load(*text);
    const Mechanism* mechanism = FindMechanism(root["mechanism"].as<std::string>(""));
    if (!mechanism) return false;
    const auto task = mechanism->ParseTask(*text, path);
    if (!task) return std::fprintf(stderr, "%s\n", ToString(task.error()).c_str()), false;
    MechanismFamily family = mechanism->Family(**task);
    RandomStream rng(seed, 11);
    *problem = {std::move(family.system), std::move(family.symmetries), family.make_start_pair(rng),
                named.known_classes, named.count_is_known};
    return true;
  }
  return false;
}

}  // namespace synth::bench
