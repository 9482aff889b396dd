#include "ui/input_queue.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <deque>
#include <set>

namespace simplicia::ui {

namespace {

InputQueue* queueOf(GLFWwindow* window)
{
    return static_cast<InputQueue*>(glfwGetWindowUserPointer(window));
}

bool isModifier(int key)
{
    return key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT || key == GLFW_KEY_LEFT_CONTROL ||
           key == GLFW_KEY_RIGHT_CONTROL || key == GLFW_KEY_LEFT_ALT || key == GLFW_KEY_RIGHT_ALT ||
           key == GLFW_KEY_LEFT_SUPER || key == GLFW_KEY_RIGHT_SUPER;
}

} // namespace

void InputQueue::onKey(GLFWwindow* window, int key, int scancode, int action, int mods)
{
    InputQueue* q = queueOf(window);
    if (q == nullptr) {
        return;
    }
    Event ev;
    ev.key = key;
    ev.scancode = scancode;
    ev.action = action;
    ev.mods = mods;
    q->m_queue.push_back(ev);
}

void InputQueue::onChar(GLFWwindow* window, unsigned codepoint)
{
    InputQueue* q = queueOf(window);
    if (q == nullptr) {
        return;
    }
    Event ev;
    ev.character = true;
    ev.codepoint = codepoint;
    q->m_queue.push_back(ev);
}

void InputQueue::onMouseButton(GLFWwindow* window, int button, int action, int mods)
{
    InputQueue* q = queueOf(window);
    if (q == nullptr) {
        return;
    }
    Event ev;
    ev.mouse = true;
    ev.key = button;
    ev.action = action;
    ev.mods = mods;
    ev.x = q->m_cursorX; // where the motion events say the cursor was at the press (XQueryPointer, behind
    ev.y = q->m_cursorY; // glfwGetCursorPos, can answer for another moment)
    q->m_queue.push_back(ev);
}

void InputQueue::onCursor(GLFWwindow* window, double x, double y)
{
    InputQueue* q = queueOf(window);
    if (q == nullptr) {
        return;
    }
    q->m_cursorX = x;
    q->m_cursorY = y;
    q->m_cursorKnown = true;

    if (q->m_imguiCursor != nullptr) {
        q->m_imguiCursor(window, x, y);
    }
}

void InputQueue::onDrop(GLFWwindow* window, int count, const char** paths)
{
    InputQueue* q = queueOf(window);
    if (q == nullptr) {
        return;
    }
    for (int i = 0; i < count; ++i) {
        q->m_dropped.emplace_back(paths[i]);
    }
}

namespace {

/// A key whose press means something beyond the character it types: not printable, or with Ctrl, Alt or Super.
bool isCommandPress(int key, int action, int mods)
{
    if (action != GLFW_PRESS || isModifier(key)) {
        return false;
    }
    const bool printable = key >= GLFW_KEY_SPACE && key <= GLFW_KEY_GRAVE_ACCENT;
    return !printable || (mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) != 0;
}

} // namespace

void InputQueue::toImGui(GLFWwindow* window, const Event& ev)
{
    if (ev.character) {
        if (m_imguiChar != nullptr) {
            m_imguiChar(window, ev.codepoint);
        }
        return;
    }
    if (ev.mouse) {
        if (m_imguiMouse != nullptr) {
            m_imguiMouse(window, ev.key, ev.action, ev.mods);
        }
        return;
    }
    if (m_imguiKey != nullptr) {
        m_imguiKey(window, ev.key, ev.scancode, ev.action, ev.mods);
    }
    if (ev.action == GLFW_PRESS || (ev.action == GLFW_REPEAT && (ev.key == GLFW_KEY_Z || ev.key == GLFW_KEY_Y))) {
        m_presses.push_back({ev.key, ev.mods});
    }
}

void InputQueue::install(GLFWwindow* window)
{
    glfwSetWindowUserPointer(window, this);
    m_imguiKey = glfwSetKeyCallback(window, &onKey);
    m_imguiChar = glfwSetCharCallback(window, &onChar);
    m_imguiMouse = glfwSetMouseButtonCallback(window, &onMouseButton);
    m_imguiCursor = glfwSetCursorPosCallback(window, &onCursor);
    glfwSetDropCallback(window, &onDrop);
}

void InputQueue::uninstall(GLFWwindow* window)
{
    // ImGui's own callbacks back in place, so that its shutdown finds what it installed.
    glfwSetKeyCallback(window, m_imguiKey);
    glfwSetCharCallback(window, m_imguiChar);
    glfwSetMouseButtonCallback(window, m_imguiMouse);
    glfwSetCursorPosCallback(window, m_imguiCursor);
    glfwSetDropCallback(window, nullptr);
    glfwSetWindowUserPointer(window, nullptr);
}

void InputQueue::deliver(GLFWwindow* window, bool textInput)
{
    std::set<int> changed; // keys whose state ImGui saw change this frame
    std::vector<Event> setAside;
    setAside.swap(m_setAside);
    for (const Event& ev : setAside) {
        toImGui(window, ev);
        changed.insert(ev.key);
    }
    bool typed = false;         // a character went to ImGui this frame
    bool command = false;       // a command key was pressed this frame
    bool modifierAside = false; // a modifier's release waits for the next frame
    bool pressed = false;       // a key was pressed this frame
    m_pressAt = false;
    while (!m_queue.empty()) {
        const Event ev = m_queue.front();
        if (ev.mouse) {
            if (ev.action == GLFW_PRESS && modifierAside) {
                break; // not a Ctrl+click when Ctrl was let go before it
            }
            // A press ends the frame's share: the modifiers held for a Ctrl+click stay down for it, and what was
            // typed after the click goes to what the click activated.
            toImGui(window, ev);
            m_queue.pop_front();
            if (ev.action == GLFW_PRESS) {
                m_charactersIgnored = false;
                m_pressAt = m_cursorKnown;
                m_pressX = ev.x;
                m_pressY = ev.y;
                break;
            }
            continue;
        }
        if (ev.character) {
            if (command || modifierAside) {
                break; // after a shortcut; or ImGui, seeing Ctrl held, would drop it
            }
            if (!textInput && !m_charactersIgnored && m_characterWait < kCharacterWaitFrames) {
                ++m_characterWait;
                break;
            }
            // Once a character went where no field took it, the next ones do not wait (a letter key held down
            // outside a text field must not pile up), until a shortcut or a click may open a field again.
            m_charactersIgnored = !textInput;
            m_characterWait = 0;
            typed = true;
        } else if (ev.action != GLFW_REPEAT) {
            // A modifier let go after a key was pressed this frame waits too: ImGui reads the modifiers' state,
            // and Ctrl+A must reach it with Ctrl down.
            const bool releaseAfterPress = ev.action == GLFW_RELEASE && isModifier(ev.key) && pressed;
            if (changed.count(ev.key) > 0 || releaseAfterPress) {
                const bool alreadyAside =
                    std::any_of(m_setAside.begin(), m_setAside.end(), [&](const Event& a) { return a.key == ev.key; });
                if (ev.action != GLFW_RELEASE || alreadyAside) {
                    break;
                }
                m_setAside.push_back(ev);
                m_queue.pop_front();
                modifierAside = modifierAside || isModifier(ev.key);
                continue;
            }
            if (ev.action == GLFW_PRESS && modifierAside) {
                break; // ImGui would see it with the modifier still held
            }
            if (isCommandPress(ev.key, ev.action, ev.mods)) {
                if (typed || (command && textInput)) {
                    break;
                }
                command = true;
                m_charactersIgnored = false;
            }
            changed.insert(ev.key);
            pressed = pressed || ev.action == GLFW_PRESS;
        }
        toImGui(window, ev);
        m_queue.pop_front();
    }
}

void InputQueue::placeMouseForPress() const
{
    if (m_pressAt) {
        ImGui::GetIO().MousePos = ImVec2(static_cast<float>(m_pressX), static_cast<float>(m_pressY));
    }
}

std::vector<KeyPress> InputQueue::takeKeyPresses()
{
    std::vector<KeyPress> out;
    out.swap(m_presses);
    return out;
}

std::vector<std::string> InputQueue::takeDroppedFiles()
{
    std::vector<std::string> out;
    out.swap(m_dropped);
    return out;
}

bool InputQueue::pending() const
{
    return !m_queue.empty() || !m_setAside.empty();
}

} // namespace simplicia::ui
