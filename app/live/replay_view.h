#pragma once
// `agrl replay --view`: demonstrations played in the terminal.

#include <string>

namespace agrl::live {

/// Plays the demonstrations of the file at `path` in the terminal at their
/// recorded rate, from `demo` on, with pause, step and seek keys; `view`:
/// a --view value. InputError for a bad file, index or view, or without a
/// terminal.
void RunReplayTerminal(const std::string& path, int demo, const std::string& view);

}  // namespace agrl::live
