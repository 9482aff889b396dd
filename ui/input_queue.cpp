#include "ui/input_queue.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <set>

namespace simplicia::ui {

namespace {

struct InputEvent {
    bool character = false;
    int key = 0;
    int scancode = 0;
    int action = 0;
    int mods = 0;
    unsigned codepoint = 0;
};

std::deque<InputEvent> g_queue;
std::vector<InputEvent> g_setAside; ///< releases of keys pressed in the last frame, delivered first in the next
std::vector<KeyPress> g_presses;
int g_characterWait = 0;            ///< frames the character at the head has waited for a text field
GLFWkeyfun g_imguiKey = nullptr;
GLFWcharfun g_imguiChar = nullptr;

void onKey(GLFWwindow*, int key, int scancode, int action, int mods)
{
    g_queue.push_back({false, key, scancode, action, mods, 0});
}

void onChar(GLFWwindow*, unsigned codepoint)
{
    InputEvent ev;
    ev.character = true;
    ev.codepoint = codepoint;
    g_queue.push_back(ev);
}

bool isModifier(int key)
{
    return key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT || key == GLFW_KEY_LEFT_CONTROL ||
           key == GLFW_KEY_RIGHT_CONTROL || key == GLFW_KEY_LEFT_ALT || key == GLFW_KEY_RIGHT_ALT ||
           key == GLFW_KEY_LEFT_SUPER || key == GLFW_KEY_RIGHT_SUPER;
}

/// A key whose press means something beyond the character it types: not printable, or with Ctrl, Alt or Super.
bool isCommandPress(const InputEvent& ev)
{
    if (ev.action != GLFW_PRESS || isModifier(ev.key)) {
        return false;
    }
    const bool printable = ev.key >= GLFW_KEY_SPACE && ev.key <= GLFW_KEY_GRAVE_ACCENT;
    return !printable || (ev.mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) != 0;
}

void toImGui(GLFWwindow* window, const InputEvent& ev)
{
    static const bool debug = std::getenv("SIMPLICIA_DEBUG_INPUT") != nullptr;
    if (debug) {
        std::fprintf(stderr, "input %s key %d action %d mods %d char %u\n", ev.character ? "char" : "key", ev.key,
                     ev.action, ev.mods, ev.codepoint);
    }
    if (ev.character) {
        if (g_imguiChar != nullptr) {
            g_imguiChar(window, ev.codepoint);
        }
        return;
    }
    if (g_imguiKey != nullptr) {
        g_imguiKey(window, ev.key, ev.scancode, ev.action, ev.mods);
    }
    if (ev.action == GLFW_PRESS || (ev.action == GLFW_REPEAT && (ev.key == GLFW_KEY_Z || ev.key == GLFW_KEY_Y))) {
        g_presses.push_back({ev.key, ev.mods});
    }
}

} // namespace

void installInputQueue(GLFWwindow* window)
{
    g_imguiKey = glfwSetKeyCallback(window, &onKey);
    g_imguiChar = glfwSetCharCallback(window, &onChar);
}

void deliverInput(GLFWwindow* window, bool textInput)
{
    std::set<int> changed; // keys whose state ImGui saw change this frame
    std::vector<InputEvent> setAside;
    setAside.swap(g_setAside);
    for (const InputEvent& ev : setAside) {
        toImGui(window, ev);
        changed.insert(ev.key);
    }
    static const bool debugFrames = std::getenv("SIMPLICIA_DEBUG_INPUT") != nullptr;
    if (debugFrames && !g_queue.empty()) {
        std::fprintf(stderr, "frame: %zu queued, text input %d\n", g_queue.size(), textInput ? 1 : 0);
    }
    bool typed = false;   // a character went to ImGui this frame
    bool command = false; // a command key was pressed this frame
    while (!g_queue.empty()) {
        const InputEvent ev = g_queue.front();
        if (ev.character) {
            if (command) {
                break;
            }
            if (!textInput && g_characterWait < kCharacterWaitFrames) {
                ++g_characterWait;
                break;
            }
            g_characterWait = 0;
            typed = true;
        } else if (ev.action != GLFW_REPEAT) {
            if (changed.count(ev.key) > 0) {
                const bool alreadyAside = std::any_of(g_setAside.begin(), g_setAside.end(),
                                                      [&](const InputEvent& a) { return a.key == ev.key; });
                if (ev.action != GLFW_RELEASE || alreadyAside) {
                    break;
                }
                g_setAside.push_back(ev);
                g_queue.pop_front();
                continue;
            }
            if (isCommandPress(ev)) {
                if (typed) {
                    break;
                }
                command = true;
            }
            changed.insert(ev.key);
        }
        toImGui(window, ev);
        g_queue.pop_front();
    }
}

std::vector<KeyPress> takeKeyPresses()
{
    std::vector<KeyPress> out;
    out.swap(g_presses);
    return out;
}

bool inputPending()
{
    return !g_queue.empty() || !g_setAside.empty();
}

} // namespace simplicia::ui
