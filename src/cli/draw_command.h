// The drawing part of `synth draw`, for commands that draw after a run (--svg N).
#pragma once

#include <string>

namespace synth::cli {

// Draws the first `top` candidates of DIR/linkages.csv (fewer when it lists fewer) into
// DIR/drawings/candidate-K.svg and candidate-K-animated.svg, as `synth draw DIR --top N`.
// Returns the exit code of `synth draw` (0 when every drawing was written).
int DrawCandidates(const std::string& dir, int top);

}  // namespace synth::cli
