/* harness.c -- the AFL++ harness: `fuzz_readers READER FILE` (afl-fuzz gives
 * FILE as @@); exit 0 when the reader accepted the file, 1 when it refused
 * it; see fuzz/readers.h and fuzz/README.md. */
#include <stdio.h>
#include <string.h>

#include "fuzz/readers.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: fuzz_readers READER FILE (readers:");
        for (int k = 0; FUZZ_READERS[k]; k++) fprintf(stderr, " %s", FUZZ_READERS[k]);
        fprintf(stderr, ")\n");
        return 2;
    }
#ifdef __AFL_HAVE_MANUAL_CONTROL
    __AFL_INIT();
#endif
    const int r = fuzz_reader(argv[1], argv[2]);
    return r < 0 ? 2 : r; /* 0 accepted, 1 refused (afl-fuzz looks only for crashes) */
}
