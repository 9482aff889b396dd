// Fuzz target: the project loader on arbitrary bytes. Properties: parseProject returns (no crash, no hang, no
// exception); a rejection is one non-empty line starting with the file name; an accepted project serialises to
// text that parses back to an equal project (the saver and the loader agree).
#include "core/project_io.h"
#include "fuzz_main.h"

#include <string_view>

namespace simplicia::fuzz {

void fuzzOne(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::string name = "fuzz.simplicia.json";
    auto loaded = parseProject(text, name);
    if (!loaded) {
        const std::string& m = loaded.error().message;
        if (m.size() <= name.size() || m.compare(0, name.size(), name) != 0) {
            fuzzFailure("error does not start with the file name: " + m);
        }
        if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos) {
            fuzzFailure("error is more than one line: " + m);
        }
        return;
    }
    const std::string saved = serializeProject(loaded->project);
    auto again = parseProject(saved, name);
    if (!again) {
        fuzzFailure("a saved project does not load: " + again.error().message + "\n" + saved);
    }
    if (!(again->project == loaded->project)) {
        fuzzFailure("a saved project loads as a different project:\n" + saved);
    }
}

} // namespace simplicia::fuzz
