#pragma once
// Runs the built `facemap` as a user runs it, for the CLI tests of every module.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fm::test {

struct CommandResult {
    int exit = -1;
    std::string output;  // stdout and stderr
};

// `arguments` are passed through the shell; `environment` goes before the command (for
// example "env -u DISPLAY").
inline CommandResult runFacemap(const std::string& arguments, const std::string& environment = {}) {
    const std::string command = (environment.empty() ? "" : environment + " ") +
                                std::string(FACEMAP_BINARY_DIR) + "/bin/facemap " + arguments +
                                " 2>&1";
    CommandResult run;
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) {
        return run;
    }
    char buffer[4096];
    std::size_t read = 0;
    while ((read = fread(buffer, 1, sizeof buffer, pipe)) > 0) {
        run.output.append(buffer, read);
    }
    const int status = pclose(pipe);
    run.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

}  // namespace fm::test
