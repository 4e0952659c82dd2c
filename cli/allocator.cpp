// cli/allocator.cpp: the memory allocator's settings for the `apsis` command.
//
// Why jemalloc, and why transparent huge pages: a briefing touches about 200 MB of fresh memory
// once (llvmpipe's 4x-MSAA framebuffers, 1600 x 1000 x 4 samples x 8 bytes = 51 MB; the two
// 2048 x 1024 Earth maps with their mipmaps; assimp's 16 MB read buffer per model). With glibc's
// malloc each 4 kB page of it is a page fault, and on this kind of (paravirtualised) machine a
// fault costs microseconds: 48,700 minor faults, a quarter of the default briefing's 1.5 s.
// jemalloc with thp:always asks the kernel for 2 MB pages (madvise(MADV_HUGEPAGE), which the
// kernel's default "madvise" mode of transparent huge pages honours): 8,200 faults, and the
// briefing takes about 1.1 s (`/usr/bin/time apsis brief data/events/default.cdm`, same
// machine, same load). glibc's own switch (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) is read from
// the environment before main and cannot be set by the program; jemalloc reads this symbol.
// The sanitizer build leaves jemalloc out (AddressSanitizer brings its own allocator), and so
// does a build where it is absent (APSIS_JEMALLOC off): then this string is unused.
extern "C" {
// metadata_thp:auto puts jemalloc's own bookkeeping on huge pages once it grows past one.
const char* malloc_conf = "thp:always,metadata_thp:auto";
}
