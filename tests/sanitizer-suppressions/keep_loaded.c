// Preloaded by scripts/test-sanitize.sh (LD_PRELOAD) into every process of the sanitizer suite; it changes
// nothing except in processes that carry AddressSanitizer, i.e. Simplicia's own programs built in build-asan/.
//
// In those, dlclose() does not unload: every library opened with dlopen stays mapped until the process exits.
// Why: Mesa's EGL and GLX vendors (loaded by glvnd with dlopen) load the DRI driver swrast_dri.so (llvmpipe)
// with dlopen and dlclose it in eglTerminate / at glvnd's teardown, i.e. before LeakSanitizer's check at exit.
// Memory that the driver still pointed to from its own globals (e.g. llvmpipe's u_mmInit heap, two 56-byte
// blocks) then has no root left and is reported as leaked, from an allocation stack whose frames lie in a
// module that is no longer mapped, so that the report shows "<unknown module>" (or a wrong module) and no
// suppression can name it. With the library kept, LSan scans its globals like any other library's and can
// name its frames. The libraries' destructors still run at exit, after the leak check.
//
// This is test support only, compiled by the script; it is not part of any Simplicia target.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stddef.h>

typedef int (*DlcloseFn)(void*);

static DlcloseFn realDlclose;
static int sanitized;

// Runs when the preload is mapped, before main (and before any dlclose): every library of the program is loaded.
__attribute__((constructor)) static void keepLoadedInit(void)
{
    sanitized = dlsym(RTLD_DEFAULT, "__asan_init") != NULL;
    realDlclose = (DlcloseFn)dlsym(RTLD_NEXT, "dlclose");
}

int dlclose(void* handle)
{
    if (sanitized || realDlclose == NULL) {
        return 0;
    }
    return realDlclose(handle);
}
