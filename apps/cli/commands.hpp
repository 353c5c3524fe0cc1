// The subcommands of `reebshape`. Each registers its options on the CLI11 app and returns
// the function that runs it (returning the process exit code).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "context.hpp"

namespace reebshape::cli {

using Runner = std::function<int()>;

Runner add_info_command(CLI::App& app, const Context& ctx);
Runner add_repair_command(CLI::App& app, const Context& ctx);
Runner add_render_command(CLI::App& app, const Context& ctx);
Runner add_generate_command(CLI::App& app, const Context& ctx);
Runner add_field_command(CLI::App& app, const Context& ctx);
Runner add_reeb_command(CLI::App& app, const Context& ctx);
Runner add_skeleton_command(CLI::App& app, const Context& ctx);
Runner add_segment_command(CLI::App& app, const Context& ctx);
Runner add_segment_all_command(CLI::App& app, const Context& ctx);
Runner add_eval_seg_command(CLI::App& app, const Context& ctx);
Runner add_index_command(CLI::App& app, const Context& ctx);
Runner add_eval_retrieval_command(CLI::App& app, const Context& ctx);
Runner add_eval_landmarks_command(CLI::App& app, const Context& ctx);

}  // namespace reebshape::cli
