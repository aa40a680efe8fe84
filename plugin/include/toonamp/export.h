#pragma once
// TOONAMP_API marks a declaration that libtoonamp exports. The library is compiled with hidden
// visibility, so in a shared build only what is marked (the C API, and the C++ API's namespace)
// is visible to a game; in a static build the mark changes nothing.

#if defined(_WIN32)
#  if defined(TOONAMP_SHARED) && defined(TOONAMP_BUILDING)
#    define TOONAMP_API __declspec(dllexport)
#  elif defined(TOONAMP_SHARED)
#    define TOONAMP_API __declspec(dllimport)
#  else
#    define TOONAMP_API
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define TOONAMP_API __attribute__((visibility("default")))
#else
#  define TOONAMP_API
#endif

// TOONAMP_VISIBLE marks a public header's `namespace toonamp TOONAMP_VISIBLE {`: what the C++ API
// declares there is exported, what the sources declare in their own `namespace toonamp {` stays
// inside the library. (A Windows DLL exports the C API only.)
#if (defined(__GNUC__) || defined(__clang__)) && !defined(_WIN32)
#  define TOONAMP_VISIBLE __attribute__((visibility("default")))
#else
#  define TOONAMP_VISIBLE
#endif
