"""What the benchmark scripts beside this file share: the machine's description and the
programs' versions for a table's heading, and a Markdown file's section between two marker
lines replaced (or appended)."""
import os
import platform
import subprocess


def machine():
    """CPU model, cores, RAM, system and release, e.g. 'AMD EPYC, 2 cores, 24 GB RAM, Linux 6.1'."""
    model = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            kb = int(f.readline().split()[1])
            mem = ", %.0f GB RAM" % (kb / 1024 / 1024)
    except (OSError, ValueError, IndexError):
        pass
    return "%s, %d cores%s, %s %s" % (model, os.cpu_count() or 0, mem, platform.system(),
                                        platform.release())


def version(cmd):
    """The first line cmd prints that is not blank and is not about a configuration file
    (POV-Ray's --version starts with its configuration files' names), or 'unknown'."""
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        for line in p.stdout.splitlines():
            if line.strip() and "configuration file" not in line:
                return line.strip()
    except OSError:
        pass
    return "unknown"


def replace_marked_section(path, begin, end, section):
    """Writes section (which starts with the begin line and ends with the end line) in place of
    the file's text from begin to end, or appends it after a blank line when there is none."""
    text = ""
    if os.path.exists(path):
        with open(path) as f:
            text = f.read()
    a, b = text.find(begin), text.find(end)
    if a >= 0 and b > a:
        rest = text[b + len(end):]
        text = text[:a] + section + (rest[1:] if rest.startswith("\n") else rest)
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + section
    with open(path, "w") as f:
        f.write(text)
