#pragma once
// Internal: what the hot loops need from the compiler.
//
// TOONAMP_CLONES: build a function three times, for x86-64-v4 (AVX-512), AVX2 and baseline x86-64,
// and pick at load time. Every loop is element-wise IEEE arithmetic without FMA (the plugin is
// built with -ffp-contract=off, so the v4 clone fuses nothing either), so all clones give the
// same bits.
// TOONAMP_IVDEP: the loop writes arrays it does not read at other indices; without it GCC's runtime
// alias checks exceed their limit and it falls back to scalar code.
// TOONAMP_HOT: a function of the per-step path. GCC puts these in .text.hot, which the linker
// gathers in one place: a world of many small objects runs the whole path once per object, and
// its code, spread over the library in link order, overflows the L1 instruction cache (docs/
// PERFORMANCE.md, "The world split by job").
//
// Files with hot loops also build with -O3 -fno-trapping-math at any build type (GCC;
// TOONAMP_HOT_SOURCES in plugin/CMakeLists.txt): -O2's vectoriser refuses runtime trip counts,
// and if-conversion of selects needs no-trapping-math. Neither changes a result bit.

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(TOONAMP_NO_TARGET_CLONES)
#define TOONAMP_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define TOONAMP_CLONES
#endif

#if defined(__GNUC__) || defined(__clang__)
#define TOONAMP_HOT __attribute__((hot))
#else
#define TOONAMP_HOT
#endif

#if defined(__GNUC__) && !defined(__clang__)
#define TOONAMP_IVDEP _Pragma("GCC ivdep")
#else
#define TOONAMP_IVDEP
#endif
