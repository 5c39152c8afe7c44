#include "src/mechanisms/burmester.h"

#include "src/analysis/motion.h"
#include "src/core/check.h"
#include "src/core/input_limits.h"
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/mechanisms/fourbar_columns.h"
#include "src/mechanisms/mechanism.h"
#include "src/mechanisms/ranking.h"
#include "src/report/candidate_drawing.h"

#include <ceres/ceres.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>

namespace synth {
namespace {

constexpr int kNumDisplaced = kBurmesterNumPoses - 1;

Complex ToComplex(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
Eigen::Vector2d ToVector(Complex z) { return {z.real(), z.imag()}; }

// ---- Task file ---------------------------------------------------------------------------

// Reads a burmester task, collecting every problem with its position and key path.
class BurmesterTaskReader {
 public:
  BurmesterTaskReader(std::string_view text, const std::string& path) : text_(text), path_(path) {
    task_.path = path;
  }

  Expected<BurmesterTask> Read() {
    if (!Load()) return Fail(errors_);
    CheckTopKeys();
    CheckMechanism();
    ReadUnits();
    ReadAngles();
    ReadPoses(root_["poses"]);
    if (!errors_.empty()) return Fail(errors_);
    return task_;
  }

 private:
  bool Load() {
    try {
      root_ = YAML::Load(std::string(text_));
    } catch (const YAML::DeepRecursion& e) {
      AddErrorAt(e.mark, "", "YAML nested too deep");
      return false;
    } catch (const YAML::ParserException& e) {
      AddErrorAt(e.mark, "", "YAML syntax error: " + e.msg);
      return false;
    }
    if (!root_.IsMap()) {
      errors_.push_back({path_, 1, 1, "", "expected a map with keys mechanism and poses"});
      return false;
    }
    return true;
  }

  // Unknown and repeated keys of a map.
  void CheckKeys(const YAML::Node& map, const std::string& prefix,
                 const std::vector<std::string>& allowed) {
    std::string hint;
    for (const std::string& key : allowed) hint += (hint.empty() ? "" : ", ") + key;
    std::vector<std::string> seen;
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>("");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        AddError(entry.first, prefix + key, "unknown key (expected " + hint + ")");
      }
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        AddError(entry.first, prefix + key,
                 "duplicate key '" + key + "' (each key may appear once)");
      }
      seen.push_back(key);
    }
  }

  void CheckTopKeys() { CheckKeys(root_, "", {"mechanism", "units", "angles", "poses"}); }

  void CheckMechanism() {
    const YAML::Node mechanism = root_["mechanism"];
    if (!mechanism) {
      errors_.push_back({path_, 1, 1, "mechanism", "missing (expected: mechanism: burmester)"});
    } else if (!mechanism.IsScalar() || mechanism.as<std::string>() != "burmester") {
      AddError(mechanism, "mechanism",
               "this task is for '" + (mechanism.IsScalar() ? mechanism.as<std::string>() : "?") +
                   "', but the command is 'synth burmester' (expected: mechanism: burmester)");
    }
  }

  void ReadUnits() {
    const YAML::Node units = root_["units"];
    if (!units) return;
    if (!units.IsScalar()) {
      AddError(units, "units", "expected a word such as mm");
      return;
    }
    task_.units = units.as<std::string>();
  }

  void ReadAngles() {
    const YAML::Node angles = root_["angles"];
    if (!angles) return;
    const std::string unit = angles.IsScalar() ? angles.as<std::string>() : "";
    if (unit == "rad") {
      task_.angles_in_degrees = false;
    } else if (unit != "deg") {
      AddError(angles, "angles", "expected deg or rad");
    }
  }

  void ReadPoses(const YAML::Node& node) {
    if (!node) {
      errors_.push_back({path_, 1, 1, "poses", "missing (expected a list of 5 {x, y, theta})"});
      return;
    }
    if (!node.IsSequence()) {
      AddError(node, "poses", "expected a list of 5 poses {x: .., y: .., theta: ..}");
      return;
    }
    bool all_read = true;
    for (std::size_t i = 0; i < node.size(); ++i) {
      std::optional<Pose2> pose = ReadPose(node[i], "poses[" + std::to_string(i) + "]");
      all_read = all_read && pose.has_value();
      if (pose) task_.poses.push_back(*pose);
    }
    if (node.size() != static_cast<std::size_t>(kBurmesterNumPoses)) {
      AddError(node, "poses",
               std::to_string(node.size()) +
                   " poses; motion generation by Burmester's "
                   "method takes exactly " +
                   std::to_string(kBurmesterNumPoses) + " poses");
    } else if (all_read) {
      CheckDistinct(node);
    }
  }

  std::optional<Pose2> ReadPose(const YAML::Node& entry, const std::string& key) {
    if (!entry.IsMap()) {
      AddError(entry, key, "expected a pose {x: .., y: .., theta: ..}");
      return std::nullopt;
    }
    CheckKeys(entry, key + ".", {"x", "y", "theta"});
    const std::array<const char*, 3> names = {"x", "y", "theta"};
    std::array<double, 3> values{};
    bool ok = true;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string name = key + "." + names[k];
      const double limit = k < 2 ? kMaxCoordinate : kMaxPoseAngle;
      const std::optional<double> value = ReadNumber(entry[names[k]], entry, name, limit);
      ok = ok && value.has_value();
      values[k] = value.value_or(0.0);
    }
    if (!ok) return std::nullopt;
    const double to_radians = task_.angles_in_degrees ? std::numbers::pi / 180.0 : 1.0;
    return Pose2{{values[0], values[1]}, values[2] * to_radians};
  }

  // A finite number of magnitude at most `limit` (beyond it, squared lengths overflow or an
  // angle loses its digits).
  std::optional<double> ReadNumber(const YAML::Node& node, const YAML::Node& parent,
                                   const std::string& key, double limit) {
    if (!node) {
      AddError(parent, key, "missing");
      return std::nullopt;
    }
    double value = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
      AddError(node, key, "expected a finite number");
      return std::nullopt;
    }
    if (std::abs(value) > limit) {
      AddError(node, key, "magnitude above the limit " + FormatNumber(limit));
      return std::nullopt;
    }
    return value;
  }

  // Two equal poses leave the system with a free parameter.
  void CheckDistinct(const YAML::Node& node) {
    double scale = 1.0;
    for (const Pose2& q : task_.poses) scale = std::max(scale, q.position.cwiseAbs().maxCoeff());
    for (std::size_t i = 1; i < task_.poses.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        const Pose2 &u = task_.poses[i], &v = task_.poses[j];
        const double turn = std::remainder(u.angle - v.angle, 2.0 * std::numbers::pi);
        if ((u.position - v.position).cwiseAbs().maxCoeff() <= 1e-12 * scale &&
            std::abs(turn) <= 1e-12) {
          AddError(node[i], "poses[" + std::to_string(i) + "]",
                   "duplicate of poses[" + std::to_string(j) + "]");
        }
      }
    }
  }

  void AddError(const YAML::Node& node, std::string key, std::string message) {
    AddErrorAt(node.Mark(), std::move(key), std::move(message));
  }
  void AddErrorAt(const YAML::Mark& mark, std::string key, std::string message) {
    errors_.push_back({path_, mark.line + 1, mark.column + 1, std::move(key), std::move(message)});
  }

  std::string_view text_;
  std::string path_;
  YAML::Node root_;
  ErrorList errors_;
  BurmesterTask task_;
};

// ---- Frame -------------------------------------------------------------------------------

// The map T(w) = Q̄₁(w − P₁) of the header comment and its inverse.
struct NormalisedFrame {
  Complex origin{0.0, 0.0};
  Complex rotation{1.0, 0.0};

  explicit NormalisedFrame(const std::vector<Pose2>& poses) {
    if (poses.empty()) return;
    origin = ToComplex(poses.front().position);
    rotation = std::polar(1.0, poses.front().angle);
  }
  Complex ToNormalised(const Eigen::Vector2d& world) const {
    return std::conj(rotation) * (ToComplex(world) - origin);
  }
  Eigen::Vector2d ToWorld(Complex normalised) const {
    return ToVector(origin + rotation * normalised);
  }
};

void CheckPoseCount(const std::vector<Pose2>& poses, const char* where) {
  SYNTH_CHECK(
      static_cast<int>(poses.size()) == kBurmesterNumPoses, where,
      std::to_string(poses.size()) + " poses, expected " + std::to_string(kBurmesterNumPoses));
}

// E_j of the header comment at complex values.
Complex DyadEquation(Complex z, Complex zb, Complex g, Complex gb, Complex p, Complex pb,
                     Complex r) {
  return gb * (r * z - r * r * z - r * p) + g * (r * zb - zb - r * pb) + r * p * pb + p * zb +
         r * r * pb * z;
}

}  // namespace

Expected<BurmesterTask> ParseBurmesterTask(std::string_view yaml_text, const std::string& path) {
  return BurmesterTaskReader(yaml_text, path).Read();
}

Expected<BurmesterTask> ReadBurmesterTask(const std::string& path) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(text.error());
  return ParseBurmesterTask(*text, path);
}

// ---- System, parameters, start pair --------------------------------------------------------

PolynomialSystem BuildBurmesterSystem() {
  PolynomialSystem system;
  system.variables = {"z", "zb", "g", "gb"};
  for (int j = 2; j <= kBurmesterNumPoses; ++j) {
    const std::string s = std::to_string(j);
    for (const char* name : {"p_", "pb_", "r_"}) system.parameters.push_back(name + s);
  }
  ExpressionPool& pool = *system.pool;
  const ExprId z = pool.Variable(0), zb = pool.Variable(1), g = pool.Variable(2),
               gb = pool.Variable(3);
  for (int i = 0; i < kNumDisplaced; ++i) {
    const ExprId p = pool.Parameter(3 * i), pb = pool.Parameter(3 * i + 1),
                 r = pool.Parameter(3 * i + 2);
    const ExprId rr = pool.Mul(r, r);
    // ḡ·(r z − r² z − r p)
    const ExprId ground_bar =
        pool.Mul(gb, pool.Sub(pool.Sub(pool.Mul(r, z), pool.Mul(rr, z)), pool.Mul(r, p)));
    // g·(r z̄ − z̄ − r p̄)
    const ExprId ground = pool.Mul(g, pool.Sub(pool.Sub(pool.Mul(r, zb), zb), pool.Mul(r, pb)));
    // r p p̄ + p z̄ + r² p̄ z
    const ExprId rest = pool.Add(pool.Add(pool.Mul(r, pool.Mul(p, pb)), pool.Mul(p, zb)),
                                 pool.Mul(rr, pool.Mul(pb, z)));
    system.equations.push_back(pool.Add(pool.Add(ground_bar, ground), rest));
  }
  // Why the incidence variety is irreducible: for fixed unknowns each E_j is linear in pb_j
  // (the start pair solves it so), so the variety is the closure of a graph over the unknowns
  // and (p_j, r_j); where the coefficient of pb_j vanishes, E_j = −r_j(z − g)(zb − gb) ≠ 0
  // except on a lower-dimensional set.
  system.declared_irreducible =
      "for fixed (z, zb, g, gb) each equation is linear in its pb_j, so the incidence variety is "
      "the closure of the graph of pb_j over the unknowns and (p_j, r_j) (docs/burmester.md)";
  return system;
}

VectorXc BurmesterParameters(const std::vector<Pose2>& poses) {
  CheckPoseCount(poses, "BurmesterParameters");
  const NormalisedFrame frame(poses);
  VectorXc p(3 * kNumDisplaced);
  for (int i = 0; i < kNumDisplaced; ++i) {
    const Pose2& pose = poses[static_cast<std::size_t>(i + 1)];
    const Complex position = frame.ToNormalised(pose.position);
    p[3 * i] = position;
    p[3 * i + 1] = std::conj(position);
    p[3 * i + 2] = std::conj(frame.rotation) * std::polar(1.0, pose.angle);
  }
  return p;
}

StartPair MakeBurmesterStartPair(RandomStream& rng) {
  StartPair pair;
  pair.x = rng.ComplexNormalVector(4);
  pair.p.resize(3 * kNumDisplaced);
  const Complex z = pair.x[0], zb = pair.x[1], g = pair.x[2], gb = pair.x[3];
  for (int i = 0; i < kNumDisplaced; ++i) {
    const Complex r =
        std::exp(Complex(0.0, 2.0 * std::numbers::pi * rng.Uniform()) + 0.3 * rng.ComplexNormal());
    const Complex p = rng.ComplexNormal();
    // E_j = c1·p̄ + c0 with c1 = r(p − g + r z) and c0 = E_j at p̄ = 0.
    const Complex c1 = r * (p - g + r * z);
    const Complex c0 = DyadEquation(z, zb, g, gb, p, 0.0, r);
    pair.p[3 * i] = p;
    pair.p[3 * i + 1] = -c0 / c1;
    pair.p[3 * i + 2] = r;
  }
  return pair;
}

// ---- Dyads ---------------------------------------------------------------------------------

VectorXc EncodeBurmesterDyad(const BurmesterDyad& dyad, const std::vector<Pose2>& poses) {
  CheckPoseCount(poses, "EncodeBurmesterDyad");
  const NormalisedFrame frame(poses);
  const Complex z = frame.ToNormalised(dyad.moving), g = frame.ToNormalised(dyad.ground);
  VectorXc x(4);
  x << z, std::conj(z), g, std::conj(g);
  return x;
}

std::optional<BurmesterDyad> DecodeRealBurmesterDyad(const VectorXc& solution,
                                                     const std::vector<Pose2>& poses,
                                                     double tolerance) {
  CheckPoseCount(poses, "DecodeRealBurmesterDyad");
  SYNTH_CHECK(solution.size() == 4, "DecodeRealBurmesterDyad",
              "solution of size " + std::to_string(solution.size()) + ", expected 4");
  if (!solution.allFinite()) return std::nullopt;
  const double bound = tolerance * (1.0 + solution.norm());
  if (std::abs(solution[1] - std::conj(solution[0])) > bound ||
      std::abs(solution[3] - std::conj(solution[2])) > bound) {
    return std::nullopt;
  }
  const NormalisedFrame frame(poses);
  BurmesterDyad dyad;
  dyad.moving = frame.ToWorld(0.5 * (solution[0] + std::conj(solution[1])));
  dyad.ground = frame.ToWorld(0.5 * (solution[2] + std::conj(solution[3])));
  return dyad;
}

Eigen::Vector2d MovingPivotAt(const BurmesterDyad& dyad, const std::vector<Pose2>& poses, int j) {
  const Pose2& first = poses.front();
  const Pose2& pose = poses[static_cast<std::size_t>(j)];
  const Complex turned =
      std::polar(1.0, pose.angle - first.angle) * ToComplex(dyad.moving - first.position);
  return pose.position + ToVector(turned);
}

double DyadLengthError(const BurmesterDyad& dyad, const std::vector<Pose2>& poses) {
  const double length = (dyad.moving - dyad.ground).norm();
  double worst = 0;
  for (int j = 1; j < static_cast<int>(poses.size()); ++j) {
    worst =
        std::max(worst, std::abs((MovingPivotAt(dyad, poses, j) - dyad.ground).norm() - length));
  }
  return worst;
}

// ---- Refinement ------------------------------------------------------------------------------

namespace {

// Residual j of the real dyad equations in normalised coordinates: the crank length in pose j
// minus the one in pose 1, with Z_j = P_j + R_j(Z − P_1) (R_j the rotation from pose 1).
struct DyadLengthResidual {
  Eigen::Vector2d first_position;  // P_1
  Eigen::Vector2d position;        // P_j
  double turn = 0;                 // θ_j − θ_1

  template <typename T>
  bool operator()(const T* ground, const T* moving, T* residual) const {
    const double c = std::cos(turn), s = std::sin(turn);
    const T u = moving[0] - first_position.x(), v = moving[1] - first_position.y();
    const T zx = position.x() + c * u - s * v, zy = position.y() + s * u + c * v;
    const T lx = zx - ground[0], ly = zy - ground[1];
    const T fx = moving[0] - ground[0], fy = moving[1] - ground[1];
    residual[0] = ceres::sqrt(lx * lx + ly * ly) - ceres::sqrt(fx * fx + fy * fy);
    return true;
  }
};

// Centre and radius of the normalised coordinates: the centroid of the task origins and the
// largest distance from it of the origins and the initial joints.
struct Normalisation {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double scale = 1;
};

Normalisation NormalisationOf(const std::vector<Pose2>& poses, const BurmesterDyad& dyad) {
  Normalisation n;
  for (const Pose2& pose : poses) n.centre += pose.position;
  n.centre /= static_cast<double>(poses.size());
  double radius = 0;
  for (const Pose2& pose : poses) radius = std::max(radius, (pose.position - n.centre).norm());
  for (const Eigen::Vector2d& joint : {dyad.ground, dyad.moving}) {
    radius = std::max(radius, (joint - n.centre).norm());
  }
  n.scale = radius > 0 && std::isfinite(radius) ? radius : 1.0;
  return n;
}

}  // namespace

BurmesterDyadRefineResult RefineBurmesterDyad(const BurmesterDyad& initial,
                                              const std::vector<Pose2>& poses,
                                              const RefineOptions& options) {
  CheckPoseCount(poses, "RefineBurmesterDyad");
  BurmesterDyadRefineResult result;
  result.dyad = initial;
  RefineSummary& summary = result.summary;
  std::string why;
  if (!options.Validate(&why) || !initial.ground.allFinite() || !initial.moving.allFinite()) {
    summary.termination = RefineTermination::kFailure;
    summary.message = why.empty() ? "initial dyad is not finite" : "options: " + why;
    return result;
  }
  const Normalisation n = NormalisationOf(poses, initial);
  auto to_normalised = [&n](const Eigen::Vector2d& w) -> Eigen::Vector2d {
    return (w - n.centre) / n.scale;
  };
  std::array<double, 2> ground = {to_normalised(initial.ground).x(),
                                  to_normalised(initial.ground).y()};
  std::array<double, 2> moving = {to_normalised(initial.moving).x(),
                                  to_normalised(initial.moving).y()};
  ceres::Problem problem;
  for (int j = 1; j < kBurmesterNumPoses; ++j) {
    const Pose2& pose = poses[static_cast<std::size_t>(j)];
    auto* cost = new ceres::AutoDiffCostFunction<DyadLengthResidual, 1, 2, 2>(
        new DyadLengthResidual{to_normalised(poses.front().position), to_normalised(pose.position),
                               pose.angle - poses.front().angle});
    problem.AddResidualBlock(cost, nullptr, ground.data(), moving.data());
  }
  summary.scale = n.scale;
  summary.initial_max_residual = DyadLengthError(initial, poses);
  SolveRefinement(options, problem, summary);
  result.dyad.ground = n.centre + n.scale * Eigen::Vector2d(ground[0], ground[1]);
  result.dyad.moving = n.centre + n.scale * Eigen::Vector2d(moving[0], moving[1]);
  summary.max_residual = DyadLengthError(result.dyad, poses);
  summary.relative_residual = summary.max_residual / n.scale;
  return result;
}

// ---- Four-bars -------------------------------------------------------------------------------

MadeUpFourBar FourBarOfDyads(const BurmesterDyad& input, const BurmesterDyad& output,
                             const std::vector<Pose2>& poses) {
  return {input.ground, output.ground, input.moving, output.moving, poses.front().position};
}

double BurmesterCandidate::TransmissionMarginDegrees() const {
  return TransmissionMarginDeg(transmission);
}

double BurmesterCandidate::LongestLink() const {
  const MadeUpFourBar& m = linkage;
  return std::max({(m.C0 - m.A).norm(), (m.D0 - m.B).norm(), (m.D0 - m.C0).norm(),
                   (m.P0 - m.C0).norm(), (m.P0 - m.D0).norm(), (m.B - m.A).norm()});
}

RankingKey BurmesterCandidate::Key(double task_span) const {
  RankingKey key;
  key.defect_free = defect_free();
  key.transmission_margin_deg = TransmissionMarginDegrees();
  key.longest_link = LongestLink();
  key.task_span = task_span;
  for (const Eigen::Vector2d& joint : {linkage.A, linkage.B, linkage.C0, linkage.D0}) {
    key.coordinates.push_back(joint.x());
    key.coordinates.push_back(joint.y());
  }
  return key;
}

namespace {

// The task's extent from its origins, its radius floored at 1e-300 so that relative bounds
// stay meaningful for a tiny task.
TaskExtent PoseExtent(const std::vector<Pose2>& poses) {
  std::vector<Eigen::Vector2d> origins;
  for (const Pose2& pose : poses) origins.push_back(pose.position);
  TaskExtent extent = ExtentOf(origins);
  extent.radius = std::max(extent.radius, 1e-300);
  return extent;
}

// A refined dyad too far away, or with no length, is not a usable link (relative to the task's
// extent r: joints beyond 1e3·r, lengths up to 1e-8·r); empty when usable.
std::string DyadDiscardReason(const BurmesterDyadRefineResult& refined, const TaskExtent& extent,
                              const BurmesterSynthesisOptions& options) {
  const BurmesterDyad& d = refined.dyad;
  if (!d.ground.allFinite() || !d.moving.allFinite()) return "not_finite";
  if (!(refined.summary.max_residual <= options.max_residual * extent.radius)) {
    return "not_refined";
  }
  for (const Eigen::Vector2d& joint : {d.ground, d.moving}) {
    if ((joint - extent.centroid).norm() > 1e3 * extent.radius) return "too_large";
  }
  if ((d.ground - d.moving).norm() <= 1e-8 * extent.radius) return "zero_length_link";
  return {};
}

// The crank (A C) turns fully: a Grashof crank-rocker or double crank.
bool InputTurnsFully(GrashofType type) {
  return type == GrashofType::kCrankRocker || type == GrashofType::kDoubleCrank;
}

// Largest |coupler rotation − (θ_j − θ₁)| over the assemblies found for the task.
double WorstAngleError(const MadeUpFourBar& m, const FourBarDefects& defects,
                       const std::vector<Pose2>& poses) {
  const Complex reference = ToComplex(m.D0 - m.C0);
  double worst = 0;
  for (std::size_t j = 0; j < defects.poses.size() && j < poses.size(); ++j) {
    const FourBarPose& pose = defects.poses[j];
    const double turn = std::arg(ToComplex(pose.D - pose.C) / reference);
    const double wanted = poses[j].angle - poses.front().angle;
    worst = std::max(worst, std::abs(std::remainder(turn - wanted, 2.0 * std::numbers::pi)));
  }
  return worst;
}

// The four-bar of dyads i and j in the labelling of SynthesizeBurmester, analysed; nullopt
// when the loop cannot be assembled (flat or invalid lengths).
std::optional<BurmesterCandidate> AnalyseCandidate(const BurmesterSynthesis& synthesis, int i,
                                                   int j, const std::vector<Pose2>& poses) {
  const auto& dyads = synthesis.dyads;
  BurmesterCandidate c;
  c.input_dyad = i;
  c.output_dyad = j;
  c.linkage =
      FourBarOfDyads(dyads[static_cast<std::size_t>(i)], dyads[static_cast<std::size_t>(j)], poses);
  c.grashof = ClassifyGrashof(c.linkage);
  const MadeUpFourBar swapped =
      FourBarOfDyads(dyads[static_cast<std::size_t>(j)], dyads[static_cast<std::size_t>(i)], poses);
  const GrashofType swapped_type = ClassifyGrashof(swapped);
  if (!InputTurnsFully(c.grashof) && InputTurnsFully(swapped_type)) {
    std::swap(c.input_dyad, c.output_dyad);
    c.linkage = swapped;
    c.grashof = swapped_type;
  }
  if (c.grashof == GrashofType::kInvalid) return std::nullopt;
  std::vector<Eigen::Vector2d> origins;
  for (const Pose2& pose : poses) origins.push_back(pose.position);
  c.transmission = FindTransmissionAngleRange(c.linkage);
  c.defects = FindFourBarDefects(c.linkage, origins);
  c.worst_angle_error = WorstAngleError(c.linkage, c.defects, poses);
  const MadeUpFourBar other = FourBarOfDyads(dyads[static_cast<std::size_t>(c.output_dyad)],
                                             dyads[static_cast<std::size_t>(c.input_dyad)], poses);
  c.other_input_grashof = ClassifyGrashof(other);
  c.other_input_defects = FindFourBarDefects(other, origins);
  return c;
}

}  // namespace

namespace {

// Refines a decoded dyad, then again from the result rounded to 1e-8 of the task's extent
// (the canonical refinement of src/mechanisms/ranking.h). A dyad has 4 unknowns and its first
// refinements agree to about 1e-13 between runs, so this step is fine enough and keeps the
// long dyads exact to the last digits (the four-bar path generator needs a coarser step).
// Solutions found by different runs (seeds, threads) differ in their last bits, and so do their
// first refinements; the second starts from the same rounded point in every run and so returns
// the same bits, which makes the tables independent of the run.
BurmesterDyadRefineResult RefineTwice(const BurmesterDyad& decoded, const std::vector<Pose2>& poses,
                                      const TaskExtent& extent, const RefineOptions& options) {
  const BurmesterDyadRefineResult first = RefineBurmesterDyad(decoded, poses, options);
  const double quantum = 1e-8 * extent.radius;
  auto round = [quantum](double v) { return RoundedTo(v, quantum); };
  BurmesterDyad start = first.dyad;
  if (!start.ground.allFinite() || !start.moving.allFinite()) return first;
  start.ground = start.ground.unaryExpr(round);
  start.moving = start.moving.unaryExpr(round);
  return RefineBurmesterDyad(start, poses, PolishingOptions(options));
}

// Decodes, refines and screens the real solutions (step 1 and 2 of docs/burmester.md); the
// dyads kept are sorted by ground pivot, then moving pivot (CoordinatesBefore of ranking.h), so
// that their order does not depend on the order of the solutions.
std::vector<BurmesterDyadRefineResult> CollectDyads(const std::vector<VectorXc>& solutions,
                                                    const std::vector<Pose2>& poses,
                                                    const BurmesterSynthesisOptions& options,
                                                    BurmesterSynthesis& synthesis) {
  const TaskExtent extent = PoseExtent(poses);
  std::vector<BurmesterDyadRefineResult> kept;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    const std::optional<BurmesterDyad> dyad =
        DecodeRealBurmesterDyad(solutions[i], poses, options.real_tolerance);
    if (!dyad) continue;
    ++synthesis.real_solutions;
    BurmesterDyadRefineResult result = RefineTwice(*dyad, poses, extent, options.refine);
    result.solution = static_cast<int>(i);
    std::string reason = DyadDiscardReason(result, extent, options);
    for (const BurmesterDyadRefineResult& known : kept) {
      const double limit = options.same_dyad * extent.radius;
      if (reason.empty() && (known.dyad.ground - result.dyad.ground).norm() <= limit &&
          (known.dyad.moving - result.dyad.moving).norm() <= limit) {
        reason = "duplicate";
      }
    }
    if (!reason.empty()) {
      ++synthesis.discarded[reason];
      continue;
    }
    kept.push_back(std::move(result));
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const BurmesterDyadRefineResult& u, const BurmesterDyadRefineResult& v) {
                     const BurmesterDyad &a = u.dyad, &b = v.dyad;
                     if (CoordinatesBefore(a.ground, b.ground)) return true;
                     if (CoordinatesBefore(b.ground, a.ground)) return false;
                     return CoordinatesBefore(a.moving, b.moving);
                   });
  return kept;
}

}  // namespace

double BurmesterTaskSpan(const std::vector<Pose2>& poses) { return 2.0 * PoseExtent(poses).radius; }

BurmesterSynthesis SynthesizeBurmester(const std::vector<VectorXc>& solutions,
                                       const std::vector<Pose2>& poses,
                                       const BurmesterSynthesisOptions& options) {
  CheckPoseCount(poses, "SynthesizeBurmester");
  BurmesterSynthesis synthesis;
  const std::vector<BurmesterDyadRefineResult> refined =
      CollectDyads(solutions, poses, options, synthesis);
  for (const BurmesterDyadRefineResult& r : refined) {
    synthesis.dyads.push_back(r.dyad);
    synthesis.dyad_solutions.push_back(r.solution);
  }
  const int n = static_cast<int>(synthesis.dyads.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      std::optional<BurmesterCandidate> c = AnalyseCandidate(synthesis, i, j, poses);
      if (!c) {
        ++synthesis.discarded["flat_four_bar"];
        continue;
      }
      const RefineSummary &u = refined[static_cast<std::size_t>(i)].summary,
                          &v = refined[static_cast<std::size_t>(j)].summary;
      c->refine_residual = std::max(u.max_residual, v.max_residual);
      c->refine_status = std::string(ToString(u.converged() ? v.termination : u.termination));
      const LinkageMotion motion = SampleFourBarMotion(c->linkage, {c->linkage.P0});
      std::vector<std::vector<Eigen::Vector2d>> frames;
      for (const MotionFrame& f : motion.circuits.front().frames) frames.push_back(f.joints);
      c->footprint = FootprintOf(frames);
      synthesis.linkages.push_back(std::move(*c));
    }
  }
  // The ranking every mechanism shares (src/mechanisms/ranking.h): defect-free, compact, the
  // larger transmission margin, the shorter longest link, then the joints. There are no
  // cognate classes to renumber (two dyads make one four-bar), so every row is class 0.
  const double span = BurmesterTaskSpan(poses);
  RankCanonically(
      synthesis.linkages, [span](const BurmesterCandidate& c) { return c.Key(span); },
      [](const BurmesterCandidate&) { return 0; });
  return synthesis;
}

// ---- linkages.csv ----------------------------------------------------------------------------

std::vector<std::string> BurmesterCsvHeader() {
  std::vector<std::string> columns = {"candidate"};
  for (std::string& c : FourBarGeometryColumns()) columns.push_back(std::move(c));
  for (std::string& c : FourBarDriveColumns()) columns.push_back(std::move(c));
  for (const char* c : {"task_error", "refine_status", "refine_residual", "certified",
                        "task_angle_error_deg", "input_dyad", "output_dyad"}) {
    columns.push_back(c);
  }
  return columns;
}

std::vector<std::string> BurmesterCsvRow(int candidate, const BurmesterCandidate& c,
                                         double task_span, const std::string& certified) {
  std::vector<std::string> row = {std::to_string(candidate)};
  AppendFourBarGeometry(c.linkage, task_span, c.footprint, row);
  AppendFourBarDrive({.input_bd = false,
                      .grashof = c.grashof,
                      .defects = &c.defects,
                      .transmission = c.transmission,
                      .other_grashof = c.other_input_grashof,
                      .other_defects = &c.other_input_defects},
                     row);
  row.insert(row.end(), {FormatNumber(c.defects.worst_task_error), c.refine_status,
                         FormatNumber(c.refine_residual), certified,
                         FormatNumber(Degrees(c.worst_angle_error)), std::to_string(c.input_dyad),
                         std::to_string(c.output_dyad)});
  return row;
}

// ---- The mechanism (src/mechanisms/mechanism.h) ------------------------------------------------

namespace {

struct BurmesterTaskData final : MechanismTask {
  BurmesterTask task;
};

// summary.json's "dyads": every real dyad kept, in the order input_dyad / output_dyad number
// them. (Not a table of its own: the run's tables are keyed by candidate, which --filter and
// `synth rank` rely on.)
nlohmann::json DyadsJson(const BurmesterSynthesis& synthesis, const std::vector<Pose2>& poses) {
  nlohmann::json dyads = nlohmann::json::array();
  for (const BurmesterDyad& d : synthesis.dyads) {
    dyads.push_back({{"ground", {d.ground.x(), d.ground.y()}},
                     {"moving", {d.moving.x(), d.moving.y()}},
                     {"length", (d.moving - d.ground).norm()},
                     {"length_error", DyadLengthError(d, poses)}});
  }
  return dyads;
}

// configurations.csv: the joints of each four-bar at each task pose.
CsvTable ConfigurationsTable(const BurmesterSynthesis& synthesis) {
  CsvTable table;
  table.header = {"candidate", "task", "A_x", "A_y", "B_x", "B_y",
                  "C_x",       "C_y",  "D_x", "D_y", "P_x", "P_y"};
  for (std::size_t k = 0; k < synthesis.linkages.size(); ++k) {
    const std::vector<FourBarPose>& poses = synthesis.linkages[k].defects.poses;
    for (std::size_t j = 0; j < poses.size(); ++j) {
      std::vector<std::string> row = {std::to_string(k), std::to_string(j)};
      for (const Eigen::Vector2d& joint :
           {poses[j].A, poses[j].B, poses[j].C, poses[j].D, poses[j].P}) {
        row.push_back(FormatNumber(joint.x()));
        row.push_back(FormatNumber(joint.y()));
      }
      table.rows.push_back(std::move(row));
    }
  }
  return table;
}

// The task of a Burmester run for its drawing: the coupler point P is the task frame's origin.
Expected<bool> ReadBurmesterTasksForDrawing(const std::string& path, RunDirectory* run) {
  Expected<BurmesterTask> task = ReadBurmesterTask(path);
  if (!task) return std::unexpected(task.error());
  run->task_poses = task->poses;
  run->task_points.clear();
  for (const Pose2& pose : task->poses) run->task_points.push_back(pose.position);
  if (!task->units.empty()) run->units = task->units;
  return true;
}

// synth export of a Burmester four-bar: the units of its task file, then the four-bar's part.
bool BurmesterExportPart(const std::string& tasks_path, const MotionOptions& motion,
                         LinkageExport* out, ErrorList* errors) {
  Expected<BurmesterTask> task = ReadBurmesterTask(tasks_path);
  if (!task) return errors->insert(errors->end(), task.error().begin(), task.error().end()), false;
  out->units = task->units;
  return AddFourBarExport(motion, out, errors);
}

class BurmesterMechanismImpl final : public Mechanism {
 public:
  std::string_view name() const override { return "burmester"; }
  std::optional<MechanismDrawing> Drawing() const override {
    // A four-bar like the path generator's, its coupler point the task frame's origin.
    MechanismDrawing drawing = FourBarDrawing("burmester");
    drawing.display_name = "four-bar (motion generation)";
    drawing.read_tasks = ReadBurmesterTasksForDrawing;
    return drawing;
  }
  std::optional<ExportPart> Export() const override { return BurmesterExportPart; }
  std::string_view description() const override {
    return "Every four-bar whose coupler takes the five task poses (Burmester's dyads)";
  }
  std::string_view example_task() const override { return "tasks/burmester-five-poses.yaml"; }
  bool certify_by_default() const override { return true; }

  Expected<std::unique_ptr<const MechanismTask>> ParseTask(std::string_view text,
                                                           const std::string& path) const override {
    Expected<BurmesterTask> task = ParseBurmesterTask(text, path);
    if (!task) return std::unexpected(task.error());
    auto data = std::make_unique<BurmesterTaskData>();
    data->task = std::move(*task);
    return std::unique_ptr<const MechanismTask>(std::move(data));
  }

  MechanismFamily Family(const MechanismTask& generic) const override {
    return {.system = BuildBurmesterSystem(),
            .symmetries = {},
            .target = BurmesterParameters(TaskOf(generic).poses),
            .make_start_pair = [](RandomStream& rng) { return MakeBurmesterStartPair(rng); }};
  }

  std::vector<std::string> LinkageColumns(const MechanismTask& /*task*/) const override {
    return BurmesterCsvHeader();
  }

  CandidateResult FindCandidates(const MechanismTask& generic, const SolutionSet& set,
                                 const VectorXc& /*parameters*/,
                                 const CandidateOptions& options) const override {
    const BurmesterTask& task = TaskOf(generic);
    CandidateResult result;
    // Four solutions: the whole pipeline takes milliseconds, so Ctrl-C is checked once.
    if (options.interrupt && options.interrupt->load()) {
      result.interrupted = true;
      return result;
    }
    std::vector<VectorXc> solutions;
    for (int i = 0; i < set.num_points(); ++i) solutions.push_back(set.point(i));
    const BurmesterSynthesis synthesis = SynthesizeBurmester(solutions, task.poses);
    CsvTable linkages;
    linkages.header = BurmesterCsvHeader();
    int defect_free = 0;
    for (std::size_t k = 0; k < synthesis.linkages.size(); ++k) {
      const BurmesterCandidate& candidate = synthesis.linkages[k];
      const std::string certified = options.CertifiedColumn(
          {synthesis.dyad_solutions[static_cast<std::size_t>(candidate.input_dyad)],
           synthesis.dyad_solutions[static_cast<std::size_t>(candidate.output_dyad)]});
      linkages.rows.push_back(BurmesterCsvRow(static_cast<int>(k), candidate,
                                              BurmesterTaskSpan(task.poses), certified));
      defect_free += synthesis.linkages[k].defect_free() ? 1 : 0;
    }
    result.tables = {{"linkages.csv", std::move(linkages)},
                     {"configurations.csv", ConfigurationsTable(synthesis)}};
    result.candidates = static_cast<int>(synthesis.linkages.size());
    result.summary = {
        {"units", task.units.empty() ? nlohmann::json(nullptr) : nlohmann::json(task.units)},
        {"angles", task.angles_in_degrees ? "deg" : "rad"},
        {"real_solutions", synthesis.real_solutions},
        {"dyads", DyadsJson(synthesis, task.poses)},
        {"linkages", result.candidates},
        {"defect_free", defect_free},
        {"discarded", synthesis.discarded}};
    result.report = std::to_string(synthesis.real_solutions) + " real solutions, " +
                    std::to_string(synthesis.dyads.size()) + " dyads, " +
                    std::to_string(result.candidates) + " four-bars (" +
                    std::to_string(defect_free) + " defect-free)";
    return result;
  }

 private:
  static const BurmesterTask& TaskOf(const MechanismTask& task) {
    return static_cast<const BurmesterTaskData&>(task).task;
  }
};

}  // namespace

const Mechanism& BurmesterMechanism() {
  static const BurmesterMechanismImpl mechanism;
  return mechanism;
}

}  // namespace synth
