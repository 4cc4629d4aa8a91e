/* For running the Windows builds under Wine 8 only (never shipped in an FMU): Rust's standard library
 * (1.78 and later) takes its random seeds from ProcessPrng in bcryptprimitives.dll, a system DLL of
 * Windows 10 and later that Wine 8 does not provide. This stand-in exports ProcessPrng on top of
 * RtlGenRandom (advapi32's SystemFunction036, which Wine has), so the test master and the FMU libraries
 * it loads start. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
