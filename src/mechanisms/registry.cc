// The mechanism registry: one line per mechanism. Each is defined in its own file of this
// folder.
#include "src/mechanisms/mechanism.h"

#include <algorithm>
#include <array>

namespace synth {

const Mechanism& FourBarMechanism();
const Mechanism& Watt1Mechanism();
const Mechanism& BurmesterMechanism();

std::span<const Mechanism* const> Mechanisms() {
  static const auto kMechanisms = std::to_array<const Mechanism*>({
      &FourBarMechanism(),
      &Watt1Mechanism(),
      &BurmesterMechanism(),
  });
  return kMechanisms;
}

std::string CandidateOptions::CertifiedColumn(std::initializer_list<int> points) const {
  if (!uncertified_points) return "";
  for (int point : points) {
    if (std::find(uncertified_points->begin(), uncertified_points->end(), point) !=
        uncertified_points->end()) {
      return "false";
    }
  }
  return "true";
}

const Mechanism* FindMechanism(std::string_view name) {
  for (const Mechanism* mechanism : Mechanisms()) {
    if (mechanism->name() == name) return mechanism;
  }
  return nullptr;
}

std::optional<ExportPart> FindExportPart(std::string_view name) {
  const Mechanism* mechanism = FindMechanism(name);
  return mechanism ? mechanism->Export() : std::nullopt;
}

std::optional<MechanismDrawing> FindDrawing(std::string_view name) {
  const Mechanism* mechanism = FindMechanism(name);
  return mechanism ? mechanism->Drawing() : std::nullopt;
}

}  // namespace synth
