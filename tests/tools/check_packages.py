"""Checks that the set-up's package list installs every file that configure and the build read.

The files: what the imported targets name (BUILD/imported_files.txt), the CMake files configure
read and the libraries the build links (BUILD/build.ninja), the headers every object included
(`ninja -t deps`), and the tools in CMakeCache.txt. Each one under /usr must belong (dpkg's file
lists, as `dpkg -S` reads them) to a package of `build_packages` in .ci/packages.sh, to one they
depend on (recursively), or to what a minbase Debian has (Essential or Priority required, and
apt). A file no package owns (installed by hand, or under /usr/local) fails too.

Usage: check_packages.py BUILD_DIR PACKAGES_SH [--without PKG ...]
  --without drops packages from the list first; the test uses it to show that the check fails
  when zlib1g-dev or openimageio-tools is missing. Exit 0 when covered, 1 otherwise.
"""
import glob
import os
import re
import subprocess
import sys


def listed_packages(packages_sh):
    out = subprocess.run(["bash", "-c", 'source "$1"; printf "%s\\n" "${build_packages[@]}"', "-", packages_sh],
                         check=True, capture_output=True, text=True).stdout
    return [p for p in out.split() if p]


def read_files(build):
    """Absolute paths configure and the build read, as written in the build tree."""
    files = set()
    with open(os.path.join(build, "imported_files.txt")) as f:
        files.update(line.strip() for line in f if line.strip())
    ninja = open(os.path.join(build, "build.ninja")).read()
    # The CMake files configure read: the implicit inputs of the re-run rule.
    rerun = re.search(r"^build build\.ninja[^:]*: RERUN_CMAKE[^|\n]*\|((?:[^\n]|\$\n)*)", ninja, re.M)
    if not rerun:
        raise SystemExit("check_packages: no RERUN_CMAKE rule in build.ninja")
    files.update(p for p in re.split(r"\s+", rerun.group(1).replace("$\n", " ")) if p.startswith("/"))
    # What the build links and where it looks for headers.
    for m in re.finditer(r"^\s+(LINK_LIBRARIES|LINK_PATH|INCLUDES|FLAGS) = (.*)$", ninja, re.M):
        for word in m.group(2).split():
            word = re.sub(r"^(-isystem|-I|-L|-Wl,-rpath,)", "", word)
            files.update(p for p in word.split(":") if p.startswith("/usr"))
    # The headers every object included.
    deps = subprocess.run(["ninja", "-C", build, "-t", "deps"], check=True, capture_output=True, text=True).stdout
    files.update(line.strip() for line in deps.splitlines() if line.startswith("    /"))
    # The compiler and tools the build runs, and the libraries find modules found (ZLIB_LIBRARY for
    # FindOpenVDB.cmake); not optional finds: CTest's git or valgrind, FindOpenGL's GLU and EGL.
    wanted = r"CMAKE_CXX_COMPILER|CMAKE_CXX_COMPILER_AR|CMAKE_CXX_COMPILER_RANLIB|CMAKE_AR|CMAKE_RANLIB|" \
             r"CMAKE_LINKER|CMAKE_MAKE_PROGRAM|CCACHE_PROGRAM|PKG_CONFIG_EXECUTABLE|.*_LIBRARY(_RELEASE)?|pkgcfg_lib_.*"
    optional = {"OPENGL_glu_LIBRARY", "OPENGL_egl_LIBRARY"}
    for line in open(os.path.join(build, "CMakeCache.txt")):
        m = re.match(r"^(" + wanted + r"):(FILEPATH|PATH|STRING)=(/.*)$", line.strip())
        if m and m.group(1) not in optional:
            files.add(m.group(m.lastindex))
    return sorted(p for p in (os.path.normpath(f) for f in files) if p.startswith("/usr/") and os.path.exists(p))


def owners():
    """Path -> owning packages, from dpkg's file lists (what `dpkg -S` reads)."""
    owned = {}
    for listing in glob.glob("/var/lib/dpkg/info/*.list"):
        package = os.path.basename(listing)[:-len(".list")].split(":")[0]
        with open(listing, errors="replace") as f:
            for line in f:
                owned.setdefault(line.rstrip("\n"), set()).add(package)
    return owned


def owning_packages(path, owned):
    """The packages that install `path`: dpkg may list it with or without /usr (Debian 12 merges
    /lib into /usr/lib, but packages still list either). A link no package owns (an
    update-alternatives link such as /usr/bin/c++) counts as the file it resolves to."""
    def variants(p):
        return [p, p[len("/usr"):]] if p.startswith("/usr/") else [p, "/usr" + p]
    for name in variants(path) + variants(os.path.realpath(path)):
        if name in owned:
            return owned[name]
    return set()


def installed_packages():
    """Installed package -> (dependencies as lists of alternatives, provided names, in base)."""
    fmt = "${Package}\\t${Status}\\t${Depends}, ${Pre-Depends}\\t${Provides}\\t${Essential}\\t${Priority}\\n"
    out = subprocess.run(["dpkg-query", "-W", "-f=" + fmt], check=True, capture_output=True, text=True).stdout
    packages = {}
    for line in out.splitlines():
        name, status, depends, provides, essential, priority = line.split("\t")
        if "install ok installed" not in status:
            continue
        alternatives = []
        for dep in depends.split(","):
            names = [re.sub(r"[\s(:].*", "", a.strip()) for a in dep.split("|")]
            names = [n for n in names if n]
            if names:
                alternatives.append(names)
        provided = [re.sub(r"[\s(:].*", "", p.strip()) for p in provides.split(",") if p.strip()]
        base = essential == "yes" or priority == "required" or name == "apt"
        packages[name] = (alternatives, provided, base)
    return packages


def closure(roots, packages):
    """The roots, every installed package they depend on, recursively, and minbase's packages."""
    providers = {}
    for name, (_, provided, _) in packages.items():
        for p in provided:
            providers.setdefault(p, set()).add(name)
    seen = set()
    todo = [r for r in roots] + [n for n, (_, _, base) in packages.items() if base]
    while todo:
        name = todo.pop()
        if name in seen or name not in packages:
            continue
        seen.add(name)
        for alternatives in packages[name][0]:
            for a in alternatives:  # any installed alternative may be the one a bare machine gets
                todo.append(a)
                todo.extend(providers.get(a, ()))
    return seen


def main():
    args = sys.argv[1:]
    without = set()
    if "--without" in args:
        i = args.index("--without")
        without = set(args[i + 1:])
        args = args[:i]
    build, packages_sh = args
    listed = listed_packages(packages_sh)
    unknown = without - set(listed)
    if unknown:
        raise SystemExit(f"check_packages: --without names packages not in the list: {sorted(unknown)}")
    roots = [p for p in listed if p not in without]
    packages = installed_packages()
    missing_roots = [p for p in roots if p not in packages]
    if missing_roots:
        print(f"check_packages: listed but not installed here: {missing_roots}")
        return 1
    covered = closure(roots, packages)
    owned = owners()
    files = read_files(build)
    problems = []
    for path in files:
        by = owning_packages(path, owned)
        if not by:
            problems.append(f"{path}: no package owns it (installed by hand?)")
        elif not by & covered:
            problems.append(f"{path}: from {', '.join(sorted(by))}, which the set-up does not install")
    print(f"check_packages: {len(files)} files under /usr read by configure and build, "
          f"{len(covered)} packages from {len(roots)} listed")
    for p in problems[:40]:
        print("  " + p)
    if len(problems) > 40:
        print(f"  ... and {len(problems) - 40} more")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
