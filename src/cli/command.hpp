// cli/command.hpp — the git-style subcommand interface of the `srse` executable.
//
// main() dispatches on the first word to a Command: setup() parses options only (and throws
// UsageError), run() does the work (and throws std::exception for runtime errors). Exit status:
// 0 success, 1 runtime error, 2 usage error; errors are one line "srse: <what>: <why>".
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "core/params.hpp"
#include "io/atomic_file.hpp"
#include "run/experiment.hpp"
#include "run/protocol.hpp"
#include "run/run_config.hpp"

namespace srse::cli {

namespace po = boost::program_options;

/// A bad command line: exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Command {
 public:
  virtual ~Command() = default;
  /// Parses `args` (the words after the subcommand). Returns false if --help was printed.
  virtual bool setup(const std::vector<std::string>& args) = 0;
  virtual int run() = 0;
};

/// One row of the subcommand table: the word, the line `srse --help` shows, the factory.
struct Subcommand {
  const char* name;
  const char* summary;
  std::unique_ptr<Command> (*make)();
};
/// Every subcommand, in the order `srse --help` and srse(1) list them (a test checks the man
/// page against `srse --help`). Dispatch, help and the list all come from this table.
const std::vector<Subcommand>& subcommands();

std::unique_ptr<Command> make_run_command();
std::unique_ptr<Command> make_worlds_command();
std::unique_ptr<Command> make_experiment_command();
std::unique_ptr<Command> make_resume_command();
std::unique_ptr<Command> make_replay_command();
std::unique_ptr<Command> make_inspect_command();
std::unique_ptr<Command> make_view_command();
std::unique_ptr<Command> make_check_plugin_command();
std::unique_ptr<Command> make_sweep_command();
std::unique_ptr<Command> make_merge_command();

/// Checks a sweep's outputs before any work, as `srse experiment` does: the directory takes
/// files, none of them is a device or one of the inputs already in `roles`, a link among them
/// leads into a directory that takes files, gnuplot is there when `plot`.
void check_sweep_outputs(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& outputs,
                         bool plot, FileRoles& roles);
/// The whole of a regular file of at most `max_bytes` bytes (checked before reading); throws
/// std::runtime_error "<path>: <why>" (no such file, not a regular file, too big, unreadable).
/// With `first`, the file must begin with it (else "<path>: <not_first>"), which is checked on
/// its first bytes before the rest is read.
std::string read_sweep_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                            const std::string& what, const std::string& first = {},
                            const std::string& not_first = {});

/// The protocol file `experiment` names as srse experiment takes it (a shipped experiment's
/// name, or a file), read (at most 1 MiB) and parsed; `file` is set to its path. Throws
/// UsageError for an unknown name, ProtocolError for a bad file, std::runtime_error otherwise.
ProtocolSpec read_protocol(const std::string& experiment, std::filesystem::path& file);
/// The world file a protocol names, relative to its directory (ProtocolError naming the
/// protocol when it names none; std::runtime_error when it does not exist).
std::string protocol_world(const ProtocolSpec& spec, const std::filesystem::path& file);

/// `srse experiment ARGS` parsed as the command parses them (throws UsageError; ProtocolError
/// for a bad protocol file), its protocol read and applied: what srse sweep checks of every
/// point before any runs.
ExperimentConfig parse_experiment(const std::vector<std::string>& args);

/// A command's options, -h/--help first.
po::options_description command_options(const char* title = "Options");

/// The model options shared by every command that makes an animat (srse-model(7)).
boost::program_options::options_description model_options(Params& p);
/// Checks the values parsed by model_options; throws UsageError naming the option.
void check_model_options(const Params& p);

/// The options that describe a live run, shared by `run` and `view`: --plugin, --seed, --goal,
/// --goal-from-trial, --trials, --max-steps, --param. Defaults are `run`'s values on entry;
/// --param values collect in `params` until check_run_options.
boost::program_options::options_description run_options(RunConfig& run,
                                                         std::vector<std::string>& params,
                                                         const char* title);
/// Checks what run_options parsed (ranges, empty values) and stores --param KEY=VALUE pairs in
/// run.world_params; throws UsageError naming the option.
void check_run_options(RunConfig& run, const std::vector<std::string>& params,
                       const std::vector<std::string>& args);

/// --param KEY=VALUE words as pairs; throws UsageError for a word without '=' or key.
std::vector<std::pair<std::string, std::string>> world_params(const std::vector<std::string>& params);

/// Parses `args` against `visible` and one positional argument stored in `file` (shown as
/// `usage`), printing help for --help. Returns false when --help was given. `given`, if not
/// null, receives the parsed options (to tell an option given from its default).
bool parse_with_file(const std::string& command, const std::string& usage,
                     const boost::program_options::options_description& visible,
                     std::string& file, const std::vector<std::string>& args,
                     boost::program_options::variables_map* given = nullptr);

/// Parses `args` against `visible` plus positional `positional`, printing help for --help.
/// Returns false when --help was given. Throws UsageError for bad options.
bool parse_options(const std::string& command, const std::string& usage,
                   const boost::program_options::options_description& visible,
                   const boost::program_options::positional_options_description& positional,
                   const boost::program_options::options_description& hidden,
                   const std::vector<std::string>& args,
                   boost::program_options::variables_map* given = nullptr);

/// Whether `--name` was given on the command line (as `--name V` or `--name=V`).
bool option_given(const std::vector<std::string>& args, const std::string& name);
/// Throws UsageError "--name: must not be empty" when --name was given an empty value.
void require_nonempty(const std::vector<std::string>& args, const std::string& name,
                      const std::string& value);
/// Throws UsageError "--name: must be in LOW..HIGH" unless low <= value <= high.
void require_range(const std::string& name, std::uint64_t value, std::uint64_t low,
                   std::uint64_t high);

/// Upper bounds of the counts srse accepts (documented in the man pages): large enough for any
/// experiment, small enough that a typo is an error, not an hour of work or out of memory.
/// (kMaxTrials and kMaxStepsPerTrial, a run's, are in run/run_config.hpp: files obey them too.)
inline constexpr std::uint64_t kMaxAnimats = 100'000;
inline constexpr std::uint64_t kMaxExperimentTrials = 100'000;
inline constexpr std::uint64_t kMaxAnimatTrials = 10'000'000;  ///< animats x trials

}  // namespace srse::cli
