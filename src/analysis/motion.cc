#include "src/analysis/motion.h"

#include "src/analysis/linkage_analysis.h"
#include "src/core/check.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <tuple>

namespace synth {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Crank-angle steps per turn when a Watt I's assembled range is searched.
constexpr int kRangeSearchSteps = 1440;

Complex ToComplex(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
Eigen::Vector2d ToVector(Complex z) { return {z.real(), z.imag()}; }

void CheckOptions(const MotionOptions& options, const char* function) {
  std::string why;
  if (!options.Validate(&why)) Fatal(function, "invalid options: " + why);
}

// A stretch of crank angles driven on one assembly sign.
struct Sweep {
  double from = 0, to = 0;
  int sign = 1;
  // Ends at toggles: samples crowd towards both ends, where the crank angle is stationary and
  // the linkage moves fastest per unit of crank angle.
  bool toggles_at_ends = false;
};

MotionFrame FourBarFrame(const MadeUpFourBar& linkage, double t, int sign) {
  const FourBarPose pose = AssembleFourBar(linkage, t, sign);
  MotionFrame frame;
  frame.joints = {pose.A, pose.B, pose.C, pose.D, pose.P};
  frame.input_angle = t;
  frame.output_angle = std::arg(ToComplex(pose.D - pose.C) / ToComplex(linkage.D0 - linkage.C0));
  frame.assembly_sign = pose.assembly_sign;
  return frame;
}

// One closed circuit made of `sweeps`, each sampled without its end (the next sweep, or the
// first for the last, starts there).
MotionCircuit SampleCircuit(const MadeUpFourBar& linkage, const std::vector<Sweep>& sweeps,
                            int frames) {
  MotionCircuit circuit;
  circuit.closed = true;
  const int per_sweep = std::max(1, frames / static_cast<int>(sweeps.size()));
  for (const Sweep& sweep : sweeps) {
    for (int k = 0; k < per_sweep; ++k) {
      const double u = static_cast<double>(k) / per_sweep;
      const double t = sweep.toggles_at_ends ? 0.5 * (sweep.from + sweep.to) -
                                                   0.5 * (sweep.to - sweep.from) * std::cos(kPi * u)
                                             : sweep.from + (sweep.to - sweep.from) * u;
      circuit.frames.push_back(FourBarFrame(linkage, t, sweep.sign));
      circuit.path.push_back(circuit.frames.back().joints.back());
    }
  }
  return circuit;
}

double LargestJointDistance(const std::vector<Eigen::Vector2d>& a,
                            const std::vector<Eigen::Vector2d>& b) {
  double largest = 0.0;
  for (std::size_t j = 0; j < std::min(a.size(), b.size()); ++j) {
    largest = std::max(largest, (a[j] - b[j]).norm());
  }
  return largest;
}

// The largest joint displacement between consecutive frames (the closing step included).
double LargestFrameStep(const MotionCircuit& circuit) {
  double largest = 0.0;
  const std::size_t n = circuit.frames.size();
  for (std::size_t k = 0; k + 1 < n + (circuit.closed && n > 1 ? 1 : 0); ++k) {
    largest = std::max(largest, LargestJointDistance(circuit.frames[k].joints,
                                                     circuit.frames[(k + 1) % n].joints));
  }
  return largest;
}

// The frame of `circuits` nearest to each configuration (joints in the frames' order).
std::vector<TaskFrameMatch> MatchTasks(const std::vector<MotionCircuit>& circuits,
                                       const std::vector<std::vector<Eigen::Vector2d>>& configs) {
  std::vector<double> steps;
  for (const MotionCircuit& circuit : circuits) steps.push_back(LargestFrameStep(circuit));
  std::vector<TaskFrameMatch> matches;
  for (const std::vector<Eigen::Vector2d>& config : configs) {
    TaskFrameMatch best;
    best.distance = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < circuits.size(); ++c) {
      const std::vector<MotionFrame>& frames = circuits[c].frames;
      for (std::size_t f = 0; f < frames.size(); ++f) {
        const double distance = LargestJointDistance(frames[f].joints, config);
        if (distance < best.distance) {
          best = {static_cast<int>(c), static_cast<int>(f), distance, false};
        }
      }
    }
    if (best.distance < std::numeric_limits<double>::infinity()) {
      best.reached = best.distance <= steps[static_cast<std::size_t>(best.circuit)] + 1e-12;
    }
    matches.push_back(best);
  }
  return matches;
}

// Moves circuit `first` to the front, renumbering the matches.
void PutFirst(int first, LinkageMotion* motion) {
  if (first <= 0 || first >= static_cast<int>(motion->circuits.size())) return;
  std::rotate(motion->circuits.begin(), motion->circuits.begin() + first,
              motion->circuits.begin() + first + 1);
  for (TaskFrameMatch& match : motion->tasks) {
    if (match.circuit == first) {
      match.circuit = 0;
    } else if (match.circuit < first) {
      ++match.circuit;
    }
  }
}

using Watt1Joints7 = std::array<Eigen::Vector2d, kWatt1NumJoints>;

// The Watt I frame at crank angle t from its rotations Θ₁..Θ₄ and the end-effector pose.
MotionFrame Watt1MotionFrame(const Watt1Joints7& j, double t,
                             const std::array<Complex, 4>& rotation, const Pose2& end_effector) {
  const Complex A = ToComplex(j[kJointA]), B = ToComplex(j[kJointB]);
  const Complex C = A + rotation[0] * (ToComplex(j[kJointC]) - A);
  const Complex E = A + rotation[0] * (ToComplex(j[kJointE]) - A);
  const Complex D = B + rotation[1] * (ToComplex(j[kJointD]) - B);
  const Complex F = C + rotation[2] * (ToComplex(j[kJointF]) - ToComplex(j[kJointC]));
  const Complex G = E + rotation[3] * (ToComplex(j[kJointG]) - ToComplex(j[kJointE]));
  MotionFrame frame;
  frame.joints = {j[kJointA],  j[kJointB],  ToVector(C), ToVector(D),
                  ToVector(E), ToVector(F), ToVector(G), end_effector.position};
  frame.input_angle = t;
  frame.output_angle = end_effector.angle;
  return frame;
}

// The crank angles reached from pose 1 turning forward (sign +1) or backward, up to a turn.
double AssembledLimit(const Watt1Joints7& joints, const Pose2& pose1, int sign) {
  std::vector<double> angles;
  for (int k = 0; k <= kRangeSearchSteps; ++k)
    angles.push_back(sign * kTwoPi * k / kRangeSearchSteps);
  const std::vector<Pose2> reached = SampleWatt1Poses(joints, angles, pose1);
  if (reached.empty()) return 0.0;
  return angles[reached.size() - 1];
}

// [begin, end] ∋ 0: the crank range from pose 1 that covers every task's crank angle, widened
// by the margin and kept inside [lo, hi] where the linkage assembles.
std::pair<double, double> CoveringRange(const std::vector<Watt1Joints7>& joints_at_tasks, double lo,
                                        double hi, double margin_fraction) {
  const Complex crank0 = ToComplex(joints_at_tasks[0][kJointC] - joints_at_tasks[0][kJointA]);
  double begin = 0.0, end = 0.0;
  for (const Watt1Joints7& at : joints_at_tasks) {
    double angle = std::arg(ToComplex(at[kJointC] - at[kJointA]) / crank0);
    // The task's angle as reached in the assembled range (one of angle, angle ± 2π).
    for (double candidate : {angle, angle - kTwoPi, angle + kTwoPi}) {
      if (candidate >= lo && candidate <= hi) {
        angle = candidate;
        break;
      }
    }
    begin = std::min(begin, angle);
    end = std::max(end, angle);
  }
  const double margin = margin_fraction * std::max(end - begin, 0.1);
  return {std::max(lo, begin - margin), std::min(hi, end + margin)};
}

}  // namespace

bool MotionOptions::Validate(std::string* why) const {
  if (frames_per_circuit < 60 || frames_per_circuit > 100000) {
    if (why) *why = "frames_per_circuit must be in [60, 100000]";
    return false;
  }
  if (!(margin_fraction >= 0 && margin_fraction <= 1)) {
    if (why) *why = "margin_fraction must be in [0, 1]";
    return false;
  }
  return true;
}

LinkageMotion SampleFourBarMotion(const MadeUpFourBar& linkage,
                                  const std::vector<Eigen::Vector2d>& tasks,
                                  const MotionOptions& options) {
  CheckOptions(options, "SampleFourBarMotion");
  LinkageMotion motion;
  motion.joint_names = {"A", "B", "C", "D", "P"};
  motion.path_joint = 4;
  const int sign0 = AssemblySignOf(linkage);
  const int frames = options.frames_per_circuit;
  // Circuits in the numbering of DescribeCrankMotion (linkage_analysis.h).
  for (const CrankInterval& iv : DescribeCrankMotion(linkage).intervals) {
    if (iv.full_turn && iv.toggles.empty()) {
      motion.circuits.push_back(SampleCircuit(linkage, {{iv.begin, iv.end, sign0}}, frames));
      motion.circuits.push_back(SampleCircuit(linkage, {{iv.begin, iv.end, -sign0}}, frames));
    } else {
      const bool ends = !iv.full_turn;
      motion.circuits.push_back(SampleCircuit(
          linkage, {{iv.begin, iv.end, sign0, ends}, {iv.end, iv.begin, -sign0, ends}}, frames));
    }
  }
  std::vector<std::vector<Eigen::Vector2d>> configs;
  int task_circuit = 0;
  const std::vector<FourBarPose> poses = SolveFourBarPoses(linkage, tasks);
  for (const FourBarPose& pose : poses) configs.push_back({pose.A, pose.B, pose.C, pose.D, pose.P});
  if (!poses.empty()) task_circuit = poses[0].circuit;
  motion.tasks = MatchTasks(motion.circuits, configs);
  if (task_circuit >= 0 && task_circuit < static_cast<int>(motion.circuits.size())) {
    motion.circuits[static_cast<std::size_t>(task_circuit)].holds_tasks = true;
  }
  PutFirst(task_circuit, &motion);
  return motion;
}

LinkageMotion SampleWatt1Motion(const std::vector<Watt1Joints7>& joints_at_tasks,
                                const std::vector<Pose2>& tasks, const MotionOptions& options) {
  CheckOptions(options, "SampleWatt1Motion");
  if (joints_at_tasks.empty() || tasks.empty()) {
    Fatal("SampleWatt1Motion", "needs the joints at pose 1 and the task poses");
  }
  LinkageMotion motion;
  motion.joint_names = {"A", "B", "C", "D", "E", "F", "G", "P"};
  motion.path_joint = 7;
  const Watt1Joints7& pose1 = joints_at_tasks[0];
  const int frames = options.frames_per_circuit;
  MotionCircuit circuit;
  // Angles from pose 1 back to the range's start, then across the range; the backward part
  // only carries the assembly of pose 1 along and is dropped.
  std::vector<double> angles;
  const double hi = AssembledLimit(pose1, tasks[0], +1);
  const double lo = AssembledLimit(pose1, tasks[0], -1);
  double begin = 0.0, end = kTwoPi;
  circuit.closed = hi >= kTwoPi;
  if (!circuit.closed) {
    std::tie(begin, end) = CoveringRange(joints_at_tasks, lo, hi, options.margin_fraction);
  }
  const int lead = static_cast<int>(std::ceil(-begin / (kTwoPi / kRangeSearchSteps)));
  for (int k = 0; k < lead; ++k) angles.push_back(begin * k / lead);
  const int count = circuit.closed ? frames : frames + 1;
  for (int k = 0; k < count; ++k) angles.push_back(begin + (end - begin) * k / frames);
  std::vector<std::array<Complex, 4>> rotations;
  const std::vector<Pose2> poses = SampleWatt1Poses(pose1, angles, tasks[0], &rotations);
  for (std::size_t k = static_cast<std::size_t>(lead); k < poses.size(); ++k) {
    circuit.frames.push_back(Watt1MotionFrame(pose1, angles[k], rotations[k], poses[k]));
    circuit.path.push_back(poses[k].position);
  }
  circuit.holds_tasks = true;
  motion.circuits.push_back(std::move(circuit));
  std::vector<std::vector<Eigen::Vector2d>> configs;
  for (const Watt1Joints7& at : joints_at_tasks) configs.emplace_back(at.begin(), at.end());
  motion.tasks = MatchTasks(motion.circuits, configs);
  return motion;
}

std::vector<Watt1Joints7> Watt1JointsAtRotations(
    const Watt1Joints7& joints, const std::vector<std::array<double, 4>>& rotation_angles) {
  std::vector<Watt1Joints7> result;
  for (const std::array<double, 4>& angles : rotation_angles) {
    std::array<Complex, 4> rotation;
    for (std::size_t k = 0; k < 4; ++k) rotation[k] = std::polar(1.0, angles[k]);
    const MotionFrame frame = Watt1MotionFrame(joints, angles[0], rotation, Pose2{});
    Watt1Joints7 at;
    std::copy(frame.joints.begin(), frame.joints.begin() + kWatt1NumJoints, at.begin());
    result.push_back(at);
  }
  return result;
}

}  // namespace synth
