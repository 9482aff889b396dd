// simplicia: caricatures, animated caricatures and face morphs by simplicial deformation.
#include "app/commands.h"
#include "core/image.h"

#include <cstdio>
#include <exception>
#include <iostream>
#include <map>

namespace simplicia::app {

int badInput(const std::string& message)
{
    std::string line = message;
    for (char& c : line) {
        if (c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    std::fprintf(stderr, "simplicia: %s\n", line.c_str());
    return kExitBadInput;
}

} // namespace simplicia::app

int main(int argc, char** argv)
{
    using namespace simplicia::app;
    simplicia::configureHeapForRendering();
    try {
        CLI::App app{"Simplicia: extreme caricatures, animated caricatures and face morphs by simplicial deformation."};
        app.require_subcommand(1);
        app.set_version_flag("--version", "simplicia 0.1.0");
        std::map<CLI::App*, Runner> runners;
        auto add = [&](Runner (*fn)(CLI::App&), const char* name) {
            Runner r = fn(app);
            runners[app.get_subcommand(name)] = std::move(r);
        };
        add(addInfoCommand, "info");
        add(addRenderCommand, "render");
#ifdef SIMPLICIA_HAVE_FACES
        add(addLandmarksCommand, "landmarks");
        add(addExaggerateCommand, "exaggerate");
        add(addMorphCommand, "morph");
#endif
#ifdef SIMPLICIA_HAVE_EDITOR
        add(addEditCommand, "edit");
#endif
        try {
            app.parse(argc, argv);
        } catch (const CLI::CallForHelp& e) {
            return app.exit(e);
        } catch (const CLI::CallForAllHelp& e) {
            return app.exit(e);
        } catch (const CLI::CallForVersion& e) {
            return app.exit(e);
        } catch (const CLI::ParseError& e) {
            return badInput(std::string(e.what()) + " (see simplicia --help)");
        }
        for (CLI::App* sub : app.get_subcommands()) {
            if (auto it = runners.find(sub); it != runners.end()) {
                return it->second();
            }
        }
        return badInput("no subcommand given (see simplicia --help)");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "simplicia: internal error: %s\n", e.what());
        return kExitInternal;
    } catch (...) {
        std::fprintf(stderr, "simplicia: internal error\n");
        return kExitInternal;
    }
}
