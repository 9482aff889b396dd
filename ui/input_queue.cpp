#include "ui/input_queue.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <deque>
#include <set>

namespace simplicia::ui {

namespace {

struct InputEvent {
    bool character = false;
    bool mouse = false;  ///< a mouse button: `key` is the button
    double x = 0.0;      ///< the cursor when it was pressed
    double y = 0.0;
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
bool g_charactersIgnored = false;   ///< the last character went to ImGui with no text field to take it
GLFWkeyfun g_imguiKey = nullptr;
GLFWcharfun g_imguiChar = nullptr;
GLFWmousebuttonfun g_imguiMouse = nullptr;
GLFWcursorposfun g_imguiCursor = nullptr;
double g_cursorX = 0.0;             ///< the cursor as the last motion event put it
double g_cursorY = 0.0;
bool g_cursorKnown = false;
bool g_pressAt = false;             ///< this frame delivered a mouse press: ImGui sees the cursor where it was
double g_pressX = 0.0;
double g_pressY = 0.0;

void onKey(GLFWwindow*, int key, int scancode, int action, int mods)
{
    InputEvent ev;
    ev.key = key;
    ev.scancode = scancode;
    ev.action = action;
    ev.mods = mods;
    g_queue.push_back(ev);
}

void onChar(GLFWwindow*, unsigned codepoint)
{
    InputEvent ev;
    ev.character = true;
    ev.codepoint = codepoint;
    g_queue.push_back(ev);
}

void onMouseButton(GLFWwindow* window, int button, int action, int mods)
{
    InputEvent ev;
    ev.mouse = true;
    ev.key = button;
    ev.action = action;
    ev.mods = mods;
    (void)window;
    ev.x = g_cursorX; // where the motion events say the cursor was at the press (XQueryPointer, behind
    ev.y = g_cursorY; // glfwGetCursorPos, can answer for another moment)
    g_queue.push_back(ev);
}

void onCursor(GLFWwindow* window, double x, double y)
{
    g_cursorX = x;
    g_cursorY = y;
    g_cursorKnown = true;

    if (g_imguiCursor != nullptr) {
        g_imguiCursor(window, x, y);
    }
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
    if (ev.character) {
        if (g_imguiChar != nullptr) {
            g_imguiChar(window, ev.codepoint);
        }
        return;
    }
    if (ev.mouse) {
        if (g_imguiMouse != nullptr) {
            g_imguiMouse(window, ev.key, ev.action, ev.mods);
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
    g_imguiMouse = glfwSetMouseButtonCallback(window, &onMouseButton);
    g_imguiCursor = glfwSetCursorPosCallback(window, &onCursor);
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
    bool typed = false;   // a character went to ImGui this frame
    bool command = false; // a command key was pressed this frame
    bool modifierAside = false; // a modifier's release waits for the next frame
    bool pressed = false;       // a key was pressed this frame
    g_pressAt = false;
    while (!g_queue.empty()) {
        const InputEvent ev = g_queue.front();
        if (ev.mouse) {
            if (ev.action == GLFW_PRESS && modifierAside) {
                break; // not a Ctrl+click when Ctrl was let go before it
            }
            // A press ends the frame's share: the modifiers held for a Ctrl+click stay down for it, and what was
            // typed after the click goes to what the click activated.
            toImGui(window, ev);
            g_queue.pop_front();
            if (ev.action == GLFW_PRESS) {
                g_charactersIgnored = false;
                g_pressAt = g_cursorKnown;
                g_pressX = ev.x;
                g_pressY = ev.y;
                break;
            }
            continue;
        }
        if (ev.character) {
            if (command || modifierAside) {
                break; // after a shortcut; or ImGui, seeing Ctrl held, would drop it
            }
            if (!textInput && !g_charactersIgnored && g_characterWait < kCharacterWaitFrames) {
                ++g_characterWait;
                break;
            }
            // Once a character went where no field took it, the next ones do not wait (a letter key held down
            // outside a text field must not pile up), until a shortcut or a click may open a field again.
            g_charactersIgnored = !textInput;
            g_characterWait = 0;
            typed = true;
        } else if (ev.action != GLFW_REPEAT) {
            // A modifier let go after a key was pressed this frame waits too: ImGui reads the modifiers' state,
            // and Ctrl+A must reach it with Ctrl down.
            const bool releaseAfterPress = ev.action == GLFW_RELEASE && isModifier(ev.key) && pressed;
            if (changed.count(ev.key) > 0 || releaseAfterPress) {
                const bool alreadyAside = std::any_of(g_setAside.begin(), g_setAside.end(),
                                                      [&](const InputEvent& a) { return a.key == ev.key; });
                if (ev.action != GLFW_RELEASE || alreadyAside) {
                    break;
                }
                g_setAside.push_back(ev);
                g_queue.pop_front();
                modifierAside = modifierAside || isModifier(ev.key);
                continue;
            }
            if (ev.action == GLFW_PRESS && modifierAside) {
                break; // ImGui would see it with the modifier still held
            }
            if (isCommandPress(ev)) {
                if (typed) {
                    break;
                }
                command = true;
                g_charactersIgnored = false;
            }
            changed.insert(ev.key);
            pressed = pressed || ev.action == GLFW_PRESS;
        }
        toImGui(window, ev);
        g_queue.pop_front();
    }
}

void placeMouseForPress()
{
    if (g_pressAt) {
        ImGui::GetIO().MousePos = ImVec2(static_cast<float>(g_pressX), static_cast<float>(g_pressY));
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
