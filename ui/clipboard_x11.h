#pragma once
// The current frame on the clipboard as a PNG. GLFW 3.3's clipboard carries text only, so the editor offers the
// image itself on X11's CLIPBOARD selection (targets `image/png` and `TARGETS`) from a thread with its own X
// connection and a hidden window, until another client takes the selection or the editor quits. Pasting into an
// image editor, a browser or `xclip -selection clipboard -t image/png -o` gets the PNG's bytes. Under Wayland
// without XWayland, or with no DISPLAY, offer() says so.
#include "core/expected.h"

#include <memory>
#include <vector>

namespace simplicia::ui {

class ImageClipboard {
public:
    ImageClipboard();
    ~ImageClipboard(); ///< stops offering (the selection goes with the connection)
    ImageClipboard(const ImageClipboard&) = delete;
    ImageClipboard& operator=(const ImageClipboard&) = delete;

    /// Offers these PNG bytes as the clipboard's content, replacing what this object offered before. Fails when
    /// there is no X display, the selection cannot be owned, or the PNG exceeds what the X server takes in one
    /// request (the message says how big each is).
    Expected<void> offerPng(std::vector<unsigned char> png);
    /// True while the clipboard holds what this object offered.
    bool owning() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace simplicia::ui
