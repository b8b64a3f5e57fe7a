#pragma once
// Module configuration: CLI11 options whose values may also come from a YAML
// file. The command line overrides the file; an unknown key in the file is an
// error naming the key and the file.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

namespace rgbd {

/// Reads YAML for CLI11: nested maps flatten to dash-joined option names and
/// underscores become dashes, so `mls: {search_radius: 0.03}` sets `--mls-search-radius`.
class YamlConfig : public CLI::Config {
 public:
  std::string to_config(const CLI::App* app, bool default_also, bool write_description,
                        std::string prefix) const override;
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;
};

/// The folder of the project's default config files: $RGBD_CONFIG_DIR, else
/// configDirForProgram() of the running program (/proc/self/exe).
std::string configDir();

/// The source tree's config/ for a program inside the build tree (build/bin: the
/// tests, scripts/build.sh's programs), else the installed /etc/rgbd.
std::string configDirForProgram(const std::filesystem::path& program);

/// A data file the build makes (e.g. share/rgbd/whitened_hog_model.json): `build_path` when it
/// exists, else the same name under <program>/../share/rgbd (an installed program: the package's
/// prefix, whatever it is), else `build_path` (so that the error names the expected file).
std::string dataFilePath(const std::string& build_path);

/// Adds `--config FILE` (default: configDir()/<module>.yaml when it exists) and
/// `--print-config` to `app`, reading YAML through YamlConfig.
void enableYamlConfig(CLI::App& app, const std::string& module);

/// Sets the options of `app` from a YAML file alone (no command line), as a library
/// loads its parameters; throws std::runtime_error "FILE: reason" on an unknown key or bad value.
void loadYamlOptions(CLI::App& app, const std::string& yaml_file);

/// Parses argv; on --help or an error prints the message and returns the exit
/// code to use (>= 0); returns -1 when the program should go on.
int parseCommandLine(CLI::App& app, int argc, char** argv);

}  // namespace rgbd
