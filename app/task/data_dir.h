#pragma once
// Where agrl's data lives: presets.yaml, robots/, scenes/ and tasks/.

#include <string>

namespace agrl::task {

/// agrl's data directory (presets.yaml, robots/, scenes/, tasks/): the
/// one SetDataDir() set, else ../share/agrl beside the executable, else
/// $AGRL_DATA_DIR. InputError
/// saying where it looked when neither holds it.
std::string DataDir();
/// Makes DataDir() return `dir` (checked like AGRL_DATA_DIR): for a host
/// that is not agrl's executable, such as the Python module.
void SetDataDir(const std::string& dir);
/// A file in the data directory, e.g. DataPath("tasks/task1.yaml").
std::string DataPath(const std::string& relative);

/// A task as every command and the Python module take it: a path, or the
/// name of one of agrl's own tasks ("task1" or "task1.yaml": the data
/// directory's tasks/task1.yaml) when nothing of that name is here. A path
/// is returned as given (its reader says why it cannot be read); a name
/// that is neither: InputError (ENOENT) listing agrl's tasks.
std::string ResolveTaskFile(const std::string& task);

}  // namespace agrl::task
