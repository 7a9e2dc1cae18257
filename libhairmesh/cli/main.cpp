// SPDX-License-Identifier: Apache-2.0
// hairmesh: the command-line front end. Every command takes --help; errors print one line and
// exit non-zero (1: the operation failed, 2: bad usage).
#include "cli/cli.hpp"

#include <cstdio>
#include <map>
#include <string>

namespace hairmesh {
namespace cli {

struct Entry {
    const char* summary;
    CommandFn fn;
};
static std::map<std::string, Entry>& registry()
{
    static std::map<std::string, Entry> r;
    return r;
}
Command::Command(const char* name, const char* summary, CommandFn fn)
{
    registry()[name] = {summary, fn};
}

} // namespace cli
} // namespace hairmesh

using namespace hairmesh;
using namespace hairmesh::cli;

static void printHelp(FILE* out)
{
    std::fprintf(out, "usage: hairmesh <command> [options]\n\ncommands:\n");
    for (auto& [name, e] : registry()) std::fprintf(out, "  %-12s %s\n", name.c_str(), e.summary);
    std::fprintf(out, "\nMESH is a native .hmesh file or a scalp .obj. 'hairmesh <command> --help' "
                      "for details.\n");
}

int main(int argc, char** argv)
{
    if (argc < 2) { printHelp(stderr); return 2; }
    std::string cmd = argv[1];
    try {
        if (cmd == "--help" || cmd == "-h" || cmd == "help") { printHelp(stdout); return 0; }
        if (cmd == "--version") { std::printf("hairmesh %s\n", HM_VERSION_STRING); return 0; }
        auto it = registry().find(cmd);
        if (it == registry().end())
            throw Usage("unknown command '" + cmd + "' (try hairmesh --help)");
        return it->second.fn(argc, argv);
    } catch (const Usage& e) {
        std::fprintf(stderr, "hairmesh: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        // One line: the first line of the message.
        std::string msg = e.what();
        auto nl = msg.find('\n');
        if (nl != std::string::npos) msg = msg.substr(0, nl);
        std::fprintf(stderr, "hairmesh: error: %s\n", msg.c_str());
        return 1;
    }
}
