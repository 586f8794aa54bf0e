#pragma once
// Scene files (YAML): the robot, the table and the regions of a world, read
// strictly (unknown keys, wrong types and impossible values are errors with
// file:line:column and what was expected). See docs/scenes.md.

#include <string>

#include "sim/scene.h"

namespace agrl::task {

/// The paper's arm (Baxter's left arm) as shipped in assets/.
std::string PaperArmUrdf();

/// ParseScene, which parses a scene from a YAML node, is in
/// app/task/internal/yaml.h.

/// Reads a scene file.
sim::SceneSpec LoadSceneFile(const std::string& path);

/// The resolved scene as YAML, made by the emitter (numbers that read back
/// bit for bit; robot.urdf_hash: the URDF's content hash), for demo files and
/// run directories. Its paths are relative to `relative_to`, the directory
/// the recording is written in, when one is given (ParseScene with that
/// directory as its base reads it back, also after both moved), else
/// absolute. ParseScene checks the hash.
std::string SceneYaml(const sim::SceneSpec& scene, const std::string& relative_to = "");
/// A recorded scene (SceneYaml's text) without the lines that hold where
/// its files are (its source comment, robot.urdf, robot.package_paths) and
/// without its cameras (rendering only);
/// their content stays in robot.urdf_hash. Two scenes of byte-identical files in different places
/// have the same identity.
std::string SceneIdentity(const std::string& scene_yaml);
/// FNV-1a 64 of a file's bytes, as 16 hex digits.
std::string FileHash(const std::string& path);

/// `env: point` (or --env point) on a scene: the same table and regions
/// with the point robot; `arm` keeps the scene's robot (the paper's arm
/// when the scene has the point robot).
sim::SceneSpec WithEnv(sim::SceneSpec scene, const std::string& env);

}  // namespace agrl::task
