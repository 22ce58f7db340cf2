/*
 * TEST ONLY, never part of an FMU archive: a stand-in bcryptprimitives.dll
 * for Wine 8.0, which has no such DLL. Rust's standard library on Windows
 * imports bcryptprimitives.dll!ProcessPrng (there since Windows 10) for the
 * random keys of HashMap; a DLL that imports it does not load under Wine 8.0.
 * tests/python/test_cross_platforms.py builds this next to the test master
 * (master.exe), where the loader looks first, only for DLLs that import it.
 * ProcessPrng fills the buffer from RtlGenRandom and always succeeds, as the
 * real one does.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom, advapi32 */

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000u ? 0x40000000u : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
