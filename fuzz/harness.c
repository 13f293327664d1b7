/* harness.c -- the AFL++ harness: `fuzz_readers READER FILE` (afl-fuzz gives
 * FILE as @@); see fuzz/readers.h and fuzz/README.md. */
#include <stdio.h>
#include <string.h>

#include "readers.h"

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
    return fuzz_reader(argv[1], argv[2]) < 0 ? 2 : 0;
}
