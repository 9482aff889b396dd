// simplicia_save_loop: the subject of tests/cli/test_kill.sh, which kills it with SIGKILL while it saves.
//
//   simplicia_save_loop PATH           save generations 0, 1, 2, ... of a big project to PATH with saveProject,
//                                      printing "saved G" (flushed) after each save returns
//   simplicia_save_loop --check PATH   load PATH and check it is, byte for byte, the serialisation of one
//                                      generation; print that generation and exit 0, else exit 1
//
// Generation G is the same big project (kFeatures features) with duration G, so any torn or mixed file is
// detected: it either fails to parse or differs from the serialisation of the generation it claims to be.
#include "core/project.h"
#include "core/project_io.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace simplicia {
namespace {

constexpr int kFeatures = 12000; // about 1.5 MB of JSON: a save takes long enough to be killed inside it

Project generation(int g)
{
    Project p;
    p.fps = 30.0;
    p.duration = static_cast<double>(g);
    ProjectImage me;
    me.id = "me";
    me.path = "me.png";
    p.images.push_back(me);
    for (int i = 0; i < kFeatures; ++i) {
        Feature f;
        f.id = "feature-" + std::to_string(i);
        const double x = static_cast<double>(i % 500);
        const double y = static_cast<double>(i / 500);
        if (i % 2 == 0) {
            f.kind = SimplexKind::Point;
            f.source.push_back({"me", {Vec2(x, y)}});
        } else {
            f.kind = SimplexKind::Line;
            f.source.push_back({"me", {Vec2(x, y), Vec2(x + 3.0, y + 1.5)}});
            GeometryKey key;
            key.t = 0.0;
            key.points = {Vec2(x + 0.25, y), Vec2(x + 3.5, y + 2.0)};
            f.target.push_back(key);
        }
        p.features.push_back(std::move(f));
    }
    return p;
}

int check(const char* path)
{
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto loaded = loadProject(path);
    if (!loaded) {
        std::fprintf(stderr, "save_loop: %s\n", loaded.error().message.c_str());
        return 1;
    }
    const double d = loaded->project.duration;
    if (!(d >= 0.0) || d != std::trunc(d) || d > 1e6) {
        std::fprintf(stderr, "save_loop: %s: duration %g is no generation\n", path, d);
        return 1;
    }
    const int g = static_cast<int>(d);
    if (serializeProject(generation(g)) != text) {
        std::fprintf(stderr, "save_loop: %s: differs from generation %d\n", path, g);
        return 1;
    }
    std::printf("%d\n", g);
    return 0;
}

int loop(const char* path)
{
    for (int g = 0;; ++g) {
        if (auto s = saveProject(generation(g), path); !s) {
            std::fprintf(stderr, "save_loop: %s\n", s.error().message.c_str());
            return 1;
        }
        std::printf("saved %d\n", g);
        std::fflush(stdout);
    }
}

} // namespace
} // namespace simplicia

int main(int argc, char** argv)
{
    if (argc == 3 && std::string(argv[1]) == "--check") {
        return simplicia::check(argv[2]);
    }
    if (argc == 2) {
        return simplicia::loop(argv[1]);
    }
    std::fprintf(stderr, "usage: simplicia_save_loop PATH | --check PATH\n");
    return 2;
}
