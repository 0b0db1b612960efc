#pragma once
// What every folio-* executable does around its own work (docs/tools.md): parse the command line
// with CLI11 (--help and --version exit 0, a bad command line exits 2 with CLI11's message),
// then run, turning any error into "folio-<tool>: error: <message>" on stderr and exit 1.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

namespace folio {

template <class Run> int tool_main(const char* tool, CLI::App& app, int argc, char** argv, Run&& run) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --help-all, --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    try {
        return run();
    } catch (const std::exception& e) {
        std::cerr << tool << ": error: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace folio
