#pragma once
// The editor's keyboard and mouse-button input, queued so that no key, character or click is lost or reordered
// at any frame rate. Dear ImGui 1.86
// reads key state once per frame and drops the characters no text field took that frame, so a press and release
// within one frame, two presses of a key, or characters typed while a dialog's field is still taking the keyboard
// would be lost. GLFW's key and character callbacks go into a queue instead; each frame hands ImGui the events up
// to the first that would change what an earlier one of the same frame meant (deliverInput).
#include <deque>
#include <string>
#include <vector>

struct GLFWwindow;

namespace simplicia::ui {

/// One key press of a frame (GLFW key and modifier bits), for the editor's shortcuts.
struct KeyPress {
    int key = 0;
    int mods = 0;
};

/// The frames a character waits at the head of the queue for a text field to take the keyboard.
inline constexpr int kCharacterWaitFrames = 3;

/// The queue of one window's input events, and the files dropped onto it. Owned by the editor; the window's GLFW
/// callbacks reach it through the window's user pointer while it is installed.
class InputQueue {
public:
    InputQueue() = default;
    InputQueue(const InputQueue&) = delete;
    InputQueue& operator=(const InputQueue&) = delete;

    /// Puts the queue in front of ImGui's GLFW key, character and mouse-button callbacks and takes the window's
    /// drops and user pointer. Call after ImGui_ImplGlfw_InitForOpenGL; uninstall() before ImGui's shutdown.
    void install(GLFWwindow* window);
    void uninstall(GLFWwindow* window);

    /// Before ImGui's new frame: hands ImGui this frame's share of the queue. A frame takes events in order and
    /// stops
    ///  - after a mouse-button press (a Ctrl+click keeps its Ctrl; typing after a click goes to what it activated);
    ///  - at a second change of a key already changed this frame (a release of a key pressed this frame is set
    ///    aside for the start of the next frame instead, so that ImGui sees the key down for one frame; so is a
    ///    modifier's release after any key press of the frame, so that ImGui sees Ctrl+A with Ctrl down);
    ///  - at a press or a character after a modifier's release was set aside (ImGui would see the modifier held:
    ///    Ctrl+A then "c" must not be Ctrl+C, nor the "c" dropped);
    ///  - at a character after a command key (not a printable key, or one with Ctrl, Alt or Super) was pressed, and
    ///    at a command key after a character: a shortcut that opens a text field, and Backspace or Enter after
    ///    typed text, act in the order they were typed;
    ///  - at a second command key while a text field has the keyboard (`textInput`): Enter or Esc lets the field
    ///    go, and a shortcut typed right after it (Ctrl+S) must find the field gone, not be taken for the field's;
    ///  - at a character while no text field has the keyboard (`textInput`, ImGui's WantTextInput of the frame
    ///    before), for up to kCharacterWaitFrames frames: a dialog's field takes the keyboard a frame or two after
    ///    the dialog opens. After that the character goes to ImGui, which ignores it, and the characters after it
    ///    do not wait (a letter held down outside a text field) until a command key or a click.
    void deliver(GLFWwindow* window, bool textInput);

    /// After ImGui_ImplGlfw_NewFrame (which reads the cursor now): when this frame delivered a mouse press, the
    /// cursor where the press was, so that a press handed on a frame late still lands where it was made.
    void placeMouseForPress() const;

    /// The key presses (and Z / Y repeats, for held Ctrl+Z) delivered since the last call, in order.
    std::vector<KeyPress> takeKeyPresses();

    /// The files dropped onto the window since the last call, in order.
    std::vector<std::string> takeDroppedFiles();

    /// True while events wait in the queue: the main loop polls instead of sleeping until they are delivered.
    bool pending() const;

private:
    struct Event {
        bool character = false;
        bool mouse = false; ///< a mouse button: `key` is the button
        double x = 0.0;     ///< the cursor when it was pressed
        double y = 0.0;
        int key = 0;
        int scancode = 0;
        int action = 0;
        int mods = 0;
        unsigned codepoint = 0;
    };

    static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);
    static void onChar(GLFWwindow* window, unsigned codepoint);
    static void onMouseButton(GLFWwindow* window, int button, int action, int mods);
    static void onCursor(GLFWwindow* window, double x, double y);
    static void onDrop(GLFWwindow* window, int count, const char** paths);
    void toImGui(GLFWwindow* window, const Event& ev);

    // GLFW's callback types (GLFWkeyfun, ...), without its header.
    using KeyFn = void (*)(GLFWwindow*, int, int, int, int);
    using CharFn = void (*)(GLFWwindow*, unsigned int);
    using MouseButtonFn = void (*)(GLFWwindow*, int, int, int);
    using CursorFn = void (*)(GLFWwindow*, double, double);

    std::deque<Event> m_queue;
    std::vector<Event> m_setAside; ///< releases of keys pressed in the last frame, delivered first in the next
    std::vector<KeyPress> m_presses;
    std::vector<std::string> m_dropped;
    int m_characterWait = 0;          ///< frames the character at the head has waited for a text field
    bool m_charactersIgnored = false; ///< the last character went to ImGui with no text field to take it
    KeyFn m_imguiKey = nullptr;
    CharFn m_imguiChar = nullptr;
    MouseButtonFn m_imguiMouse = nullptr;
    CursorFn m_imguiCursor = nullptr;
    double m_cursorX = 0.0; ///< the cursor as the last motion event put it
    double m_cursorY = 0.0;
    bool m_cursorKnown = false;
    bool m_pressAt = false; ///< this frame delivered a mouse press: ImGui sees the cursor where it was
    double m_pressX = 0.0;
    double m_pressY = 0.0;
};

} // namespace simplicia::ui
