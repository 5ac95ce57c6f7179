/* machine_info.h - the machine and the date a generated benchmark file was
 * made on, for its caption: `uname -m`, the CPU model from /proc/cpuinfo,
 * the online processors and the UTC date. */
#ifndef MACHINE_INFO_H
#define MACHINE_INFO_H

#include <stdio.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

/* "x86_64, AMD EPYC, nproc 2, 2026-12-13 18:30 UTC" into buf (size n). */
static inline void machine_info(char *buf, size_t n)
{
    struct utsname u;
    const char *arch = uname(&u) == 0 ? u.machine : "?";
    char cpu[128] = "?";
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (f) {
        char line[256];
        while (fgets(line, sizeof line, f))
            if (strncmp(line, "model name", 10) == 0) {
                const char *c = strchr(line, ':');
                if (c) {
                    c += strspn(c + 1, " \t") + 1;
                    snprintf(cpu, sizeof cpu, "%.*s", (int)strcspn(c, "\n"), c);
                }
                break;
            }
        fclose(f);
    }
    char date[40] = "?";
    time_t t = time(NULL);
    struct tm tm;
    if (gmtime_r(&t, &tm))
        strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", &tm);
    snprintf(buf, n, "%s, %s, nproc %ld, %s", arch, cpu, sysconf(_SC_NPROCESSORS_ONLN), date);
}

#endif
