// The frame on the X11 clipboard (clipboard_x11.h). One worker thread per offer owns the CLIPBOARD selection
// through its own connection and answers SelectionRequest events for TARGETS and image/png; all Xlib calls stay on
// that thread. The PNG goes in one property change, so it must fit the server's maximum request (16 MiB with
// BIG-REQUESTS, which every current X server has); the INCR protocol for larger transfers is not implemented.
#include "ui/clipboard_x11.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <string>
#include <thread>

#ifdef SIMPLICIA_HAVE_X11
#include <poll.h>

#include <X11/Xatom.h>
#include <X11/Xlib.h>
#endif

namespace simplicia::ui {

struct ImageClipboard::Impl {
    std::thread worker;
    std::atomic<bool> stop{false};
    std::atomic<bool> owning{false};

    void halt()
    {
        stop = true;
        if (worker.joinable()) {
            worker.join();
        }
        stop = false;
        owning = false;
    }
};

ImageClipboard::ImageClipboard()
    : m_impl(std::make_unique<Impl>())
{}

ImageClipboard::~ImageClipboard()
{
    m_impl->halt();
}

bool ImageClipboard::owning() const
{
    return m_impl->owning;
}

#ifdef SIMPLICIA_HAVE_X11

namespace {

/// The worker: owns the selection and serves it until told to stop or until another client takes it.
void serve(std::vector<unsigned char> png, std::promise<std::string> started, std::atomic<bool>& stop,
           std::atomic<bool>& owning)
{
    Display* dpy = XOpenDisplay(nullptr);
    if (dpy == nullptr) {
        started.set_value("no X display (DISPLAY is not set or the server does not answer): the clipboard needs X11");
        return;
    }
    long maxUnits = XExtendedMaxRequestSize(dpy);
    if (maxUnits == 0) {
        maxUnits = XMaxRequestSize(dpy);
    }
    const std::size_t maxBytes = static_cast<std::size_t>(maxUnits) * 4 - 256;
    if (png.size() > maxBytes) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "the frame's PNG is %.1f MB, more than this X server takes at once (%.1f MB): export the "
                      "frame instead (Ctrl+Shift+E)",
                      static_cast<double>(png.size()) / 1e6, static_cast<double>(maxBytes) / 1e6);
        started.set_value(buf);
        XCloseDisplay(dpy);
        return;
    }
    const Window window = XCreateSimpleWindow(dpy, DefaultRootWindow(dpy), 0, 0, 1, 1, 0, 0, 0);
    const Atom clipboard = XInternAtom(dpy, "CLIPBOARD", False);
    const Atom targets = XInternAtom(dpy, "TARGETS", False);
    const Atom pngAtom = XInternAtom(dpy, "image/png", False);
    XSetSelectionOwner(dpy, clipboard, window, CurrentTime);
    if (XGetSelectionOwner(dpy, clipboard) != window) {
        started.set_value("could not take the X clipboard");
        XDestroyWindow(dpy, window);
        XCloseDisplay(dpy);
        return;
    }
    XFlush(dpy);
    owning = true;
    started.set_value({});
    pollfd fd{ConnectionNumber(dpy), POLLIN, 0};
    bool lost = false;
    while (!stop && !lost) {
        if (XPending(dpy) == 0) {
            poll(&fd, 1, 100);
            continue;
        }
        XEvent ev;
        XNextEvent(dpy, &ev);
        if (ev.type == SelectionClear) {
            lost = true; // another client owns the clipboard now
        } else if (ev.type == SelectionRequest) {
            const XSelectionRequestEvent& r = ev.xselectionrequest;
            XSelectionEvent reply{};
            reply.type = SelectionNotify;
            reply.display = r.display;
            reply.requestor = r.requestor;
            reply.selection = r.selection;
            reply.target = r.target;
            reply.time = r.time;
            reply.property = None;
            const Atom property = r.property == None ? r.target : r.property; // obsolete clients name none
            if (r.target == targets) {
                const Atom list[] = {targets, pngAtom};
                XChangeProperty(dpy, r.requestor, property, XA_ATOM, 32, PropModeReplace,
                                reinterpret_cast<const unsigned char*>(list), 2);
                reply.property = property;
            } else if (r.target == pngAtom) {
                XChangeProperty(dpy, r.requestor, property, pngAtom, 8, PropModeReplace, png.data(),
                                static_cast<int>(png.size()));
                reply.property = property;
            }
            XSendEvent(dpy, r.requestor, False, 0, reinterpret_cast<XEvent*>(&reply));
            XFlush(dpy);
        }
    }
    owning = false;
    XDestroyWindow(dpy, window);
    XCloseDisplay(dpy);
}

} // namespace

Expected<void> ImageClipboard::offerPng(std::vector<unsigned char> png)
{
    m_impl->halt();
    std::promise<std::string> started;
    std::future<std::string> result = started.get_future();
    m_impl->worker =
        std::thread(serve, std::move(png), std::move(started), std::ref(m_impl->stop), std::ref(m_impl->owning));
    if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
        m_impl->halt();
        return fail("the X server did not answer within 5 s");
    }
    const std::string error = result.get();
    if (!error.empty()) {
        m_impl->halt();
        return fail(error);
    }
    return {};
}

#else

Expected<void> ImageClipboard::offerPng(std::vector<unsigned char>)
{
    return fail("this Simplicia was built without X11 (libx11-dev): the clipboard is not available; export the "
                "frame instead (Ctrl+Shift+E)");
}

#endif

} // namespace simplicia::ui
