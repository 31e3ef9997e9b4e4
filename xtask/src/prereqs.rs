//! `cargo xtask prereqs`: finds the system tools the build and the tests need (cmake, a C++
//! compiler and libclang, for the HiGHS solver and its bindgen bindings; Chromium and
//! chromedriver, for the GUI's browser tests in `crates/gui/tests/browser.rs`) and installs the
//! missing ones with apt-get when running as root.

use std::ffi::OsString;
use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Result, bail};

use crate::command;

/// One system prerequisite of the build.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Prereq {
    Cmake,
    CxxCompiler,
    Libclang,
    Chromium,
    Chromedriver,
}

impl Prereq {
    const ALL: [Self; 5] = [
        Self::Cmake,
        Self::CxxCompiler,
        Self::Libclang,
        Self::Chromium,
        Self::Chromedriver,
    ];

    /// The Debian package that provides it.
    fn apt_package(self) -> &'static str {
        match self {
            Self::Cmake => "cmake",
            Self::CxxCompiler => "g++",
            Self::Libclang => "libclang-dev",
            Self::Chromium => "chromium",
            Self::Chromedriver => "chromium-driver",
        }
    }
}

impl fmt::Display for Prereq {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Cmake => "cmake",
            Self::CxxCompiler => "C++ compiler (c++, g++ or clang++)",
            Self::Libclang => "libclang (libclang-dev)",
            Self::Chromium => "chromium (for the GUI's browser tests)",
            Self::Chromedriver => "chromedriver (chromium-driver, for the GUI's browser tests)",
        })
    }
}

/// What the prerequisites are checked for: the build needs the HiGHS tools only, the tests
/// the browser tools too.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Need {
    /// `cargo xtask reproduce-figures`: cmake, a C++ compiler and libclang.
    Build,
    /// `cargo xtask test` and `cargo xtask prereqs`: all of them.
    Tests,
}

impl Need {
    fn prereqs(self) -> &'static [Prereq] {
        match self {
            Need::Build => &Prereq::ALL[..3],
            Need::Tests => &Prereq::ALL,
        }
    }
}

/// The names of the Chromium executable, as `crates/gui/tests/browser.rs` looks for it:
/// Debian's `chromium`, then the `chromium-browser` of other distributions.
const CHROMIUM_NAMES: &[&str] = &["chromium", "chromium-browser"];

/// Where each prerequisite was found, if it was.
#[derive(Debug, Default)]
struct Findings {
    cmake: Option<PathBuf>,
    cxx_compiler: Option<PathBuf>,
    libclang: Option<PathBuf>,
    chromium: Option<PathBuf>,
    chromedriver: Option<PathBuf>,
}

impl Findings {
    /// Looks on this machine, with its `PATH` and `LIBCLANG_PATH`.
    fn of_this_machine() -> Self {
        let path = std::env::var_os("PATH");
        let libclang_path = std::env::var_os("LIBCLANG_PATH");
        Self {
            cmake: find_program(&["cmake"], path.as_ref()),
            cxx_compiler: find_program(&["c++", "g++", "clang++"], path.as_ref()),
            libclang: find_libclang(libclang_path, &system_library_dirs()),
            chromium: find_program(CHROMIUM_NAMES, path.as_ref()),
            chromedriver: find_program(&["chromedriver"], path.as_ref()),
        }
    }

    fn location(&self, prereq: Prereq) -> Option<&Path> {
        match prereq {
            Prereq::Cmake => self.cmake.as_deref(),
            Prereq::CxxCompiler => self.cxx_compiler.as_deref(),
            Prereq::Libclang => self.libclang.as_deref(),
            Prereq::Chromium => self.chromium.as_deref(),
            Prereq::Chromedriver => self.chromedriver.as_deref(),
        }
    }

    fn missing(&self, need: Need) -> Vec<Prereq> {
        need.prereqs()
            .iter()
            .copied()
            .filter(|&prereq| self.location(prereq).is_none())
            .collect()
    }

    fn print(&self, need: Need) {
        for &prereq in need.prereqs() {
            match self.location(prereq) {
                Some(location) => println!("prereqs: found {prereq}: {}", location.display()),
                None => println!("prereqs: MISSING {prereq}"),
            }
        }
    }
}

/// What to do about the missing prerequisites.
#[derive(Debug, PartialEq, Eq)]
enum Plan {
    NothingToDo,
    /// Run `apt-get update` and `apt-get install` of these packages.
    AptInstall(Vec<&'static str>),
    /// The user must install these packages; we cannot.
    AskUser {
        packages: Vec<&'static str>,
        why: &'static str,
    },
}

fn plan(missing: &[Prereq], is_root: bool, has_apt_get: bool) -> Plan {
    if missing.is_empty() {
        return Plan::NothingToDo;
    }
    let packages: Vec<&'static str> = missing.iter().map(|prereq| prereq.apt_package()).collect();
    if !is_root {
        Plan::AskUser {
            packages,
            why: "not running as root",
        }
    } else if !has_apt_get {
        Plan::AskUser {
            packages,
            why: "apt-get is not on PATH",
        }
    } else {
        Plan::AptInstall(packages)
    }
}

/// Checks the prerequisites of `need` and installs the missing ones when it can.
pub(crate) fn run(need: Need) -> Result<()> {
    let findings = Findings::of_this_machine();
    findings.print(need);
    let missing = findings.missing(need);
    let has_apt_get = find_program(&["apt-get"], std::env::var_os("PATH").as_ref()).is_some();
    match plan(&missing, is_root(), has_apt_get) {
        Plan::NothingToDo => {
            println!("prereqs: all present");
            Ok(())
        }
        Plan::AskUser { packages, why } => {
            let command = format!("sudo apt-get install -y {}", packages.join(" "));
            println!("prereqs: cannot install them ({why}); please run:");
            println!();
            println!("    {command}");
            println!();
            bail!("missing build prerequisites; install them with `{command}`")
        }
        Plan::AptInstall(packages) => {
            command::run(apt_get().arg("update"))?;
            command::run(
                apt_get()
                    .args(["install", "-y", "--no-install-recommends"])
                    .args(&packages),
            )?;

            let after = Findings::of_this_machine();
            let still_missing = after.missing(need);
            if !still_missing.is_empty() {
                after.print(need);
                let names: Vec<String> = still_missing.iter().map(ToString::to_string).collect();
                bail!("still missing after apt-get install: {}", names.join(", "));
            }
            println!("prereqs: installed {}", packages.join(" "));
            Ok(())
        }
    }
}

/// A non-interactive `apt-get` that waits for another apt or dpkg run to release its lock
/// instead of failing at once (other builds may be installing at the same time).
fn apt_get() -> Command {
    let mut apt_get = Command::new("apt-get");
    apt_get
        .env("DEBIAN_FRONTEND", "noninteractive")
        .args(["-o", "DPkg::Lock::Timeout=600"]);
    apt_get
}

/// The first of `names` found as an executable file in one of the directories of `path_var`.
fn find_program(names: &[&str], path_var: Option<&OsString>) -> Option<PathBuf> {
    let dirs: Vec<PathBuf> = std::env::split_paths(path_var?).collect();
    names.iter().find_map(|name| {
        dirs.iter()
            .map(|dir| dir.join(name))
            .find(|candidate| is_executable_file(candidate))
    })
}

fn is_executable_file(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt as _;
    fs::metadata(path).is_ok_and(|meta| meta.is_file() && meta.permissions().mode() & 0o111 != 0)
}

/// The directories where Debian and Ubuntu put libclang: `/usr/lib/llvm-*/lib` and the
/// multiarch library directory.
fn system_library_dirs() -> Vec<PathBuf> {
    let mut dirs = Vec::new();
    if let Ok(entries) = fs::read_dir("/usr/lib") {
        let mut llvm: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .filter(|entry| entry.file_name().to_string_lossy().starts_with("llvm-"))
            .map(|entry| entry.path().join("lib"))
            .collect();
        llvm.sort();
        dirs.extend(llvm);
    }
    dirs.push(PathBuf::from(format!(
        "/usr/lib/{}-linux-gnu",
        std::env::consts::ARCH
    )));
    dirs.push(PathBuf::from("/usr/lib64"));
    dirs.push(PathBuf::from("/usr/local/lib"));
    dirs
}

/// Finds libclang. `LIBCLANG_PATH` (a directory or the library itself) wins, as it does for
/// bindgen, and there a runtime-versioned `libclang.so.1` is enough. In the system directories we
/// want what libclang-dev installs (`libclang.so` or `libclang-N.so`), since that package also
/// brings the clang headers bindgen needs.
fn find_libclang(libclang_path: Option<OsString>, system_dirs: &[PathBuf]) -> Option<PathBuf> {
    if let Some(configured) = libclang_path.map(PathBuf::from) {
        if configured.is_file() {
            return Some(configured);
        }
        if let Some(found) = libclang_in(&configured, LibclangName::AnyVersion) {
            return Some(found);
        }
    }
    system_dirs
        .iter()
        .find_map(|dir| libclang_in(dir, LibclangName::Development))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LibclangName {
    /// `libclang.so`, `libclang-14.so`: the names a `-dev` package installs.
    Development,
    /// Also `libclang.so.1`, `libclang-14.so.1`: the runtime library alone.
    AnyVersion,
}

fn libclang_in(dir: &Path, accepted: LibclangName) -> Option<PathBuf> {
    let mut names: Vec<PathBuf> = fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .filter(|entry| is_libclang_file_name(&entry.file_name().to_string_lossy(), accepted))
        .map(|entry| entry.path())
        .filter(|path| path.exists())
        .collect();
    names.sort();
    names.into_iter().next()
}

/// Whether a file name is libclang's (and not, say, `libclang-cpp.so.14`, a different library).
fn is_libclang_file_name(name: &str, accepted: LibclangName) -> bool {
    let Some(rest) = name.strip_prefix("libclang") else {
        return false;
    };
    // An optional `-<version>` infix of digits and dots, as in `libclang-14.0.6.so`.
    let rest = match rest.strip_prefix('-') {
        Some(versioned) => {
            let Some(so_at) = versioned.find(".so") else {
                return false;
            };
            let version = &versioned[..so_at];
            let is_version = version.starts_with(|c: char| c.is_ascii_digit())
                && version.chars().all(|c| c.is_ascii_digit() || c == '.');
            if !is_version {
                return false;
            }
            &versioned[so_at..]
        }
        None => rest,
    };
    match rest.strip_prefix(".so") {
        Some("") => true,
        Some(suffix) => {
            accepted == LibclangName::AnyVersion
                && suffix.starts_with('.')
                && suffix[1..].chars().all(|c| c.is_ascii_digit() || c == '.')
                && suffix.len() > 1
        }
        None => false,
    }
}

/// Whether this process runs as root: the effective uid from `/proc/self/status`, else `id -u`.
fn is_root() -> bool {
    let from_proc = fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| effective_uid(&status));
    let uid = from_proc.or_else(|| {
        let output = Command::new("id").arg("-u").output().ok()?;
        String::from_utf8(output.stdout).ok()?.trim().parse().ok()
    });
    uid == Some(0)
}

/// The effective uid in the text of `/proc/<pid>/status`: the second number of its `Uid:` line
/// (real, effective, saved, filesystem).
fn effective_uid(status: &str) -> Option<u32> {
    let line = status.lines().find(|line| line.starts_with("Uid:"))?;
    line["Uid:".len()..].split_whitespace().nth(1)?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_uid_is_the_second_field_of_the_uid_line() {
        let status =
            "Name:\tcat\nUmask:\t0022\nUid:\t1000\t0\t0\t0\nGid:\t1000\t1000\t1000\t1000\n";
        assert_eq!(effective_uid(status), Some(0));
        assert_eq!(effective_uid("Uid:\t1000\t1000\t1000\t1000\n"), Some(1000));
        assert_eq!(effective_uid("Name:\tcat\n"), None);
    }

    #[test]
    fn libclang_file_names() {
        use LibclangName::{AnyVersion, Development};
        for name in ["libclang.so", "libclang-14.so", "libclang-14.0.6.so"] {
            assert!(is_libclang_file_name(name, Development), "{name}");
            assert!(is_libclang_file_name(name, AnyVersion), "{name}");
        }
        for name in ["libclang.so.1", "libclang-14.so.1", "libclang-14.so.14.0.6"] {
            assert!(!is_libclang_file_name(name, Development), "{name}");
            assert!(is_libclang_file_name(name, AnyVersion), "{name}");
        }
        for name in [
            "libclang-cpp.so.14",
            "libclang-cpp.so",
            "libclangBasic.a",
            "libclang.a",
            "libclang-.so",
            "libclang.so.",
            "libclang.so.x",
            "libLLVM-14.so",
        ] {
            assert!(!is_libclang_file_name(name, AnyVersion), "{name}");
        }
    }

    #[test]
    fn plan_installs_only_what_is_missing_and_only_as_root() {
        assert_eq!(plan(&[], false, false), Plan::NothingToDo);
        assert_eq!(
            plan(&[Prereq::Cmake, Prereq::Libclang], true, true),
            Plan::AptInstall(vec!["cmake", "libclang-dev"])
        );
        assert_eq!(
            plan(&[Prereq::CxxCompiler], false, true),
            Plan::AskUser {
                packages: vec!["g++"],
                why: "not running as root"
            }
        );
        assert!(matches!(
            plan(&[Prereq::Cmake], true, false),
            Plan::AskUser { .. }
        ));
    }

    #[test]
    fn the_browser_tools_are_installed_from_debian_packages() {
        assert_eq!(
            plan(&[Prereq::Chromium, Prereq::Chromedriver], true, true),
            Plan::AptInstall(vec!["chromium", "chromium-driver"])
        );
        assert_eq!(
            plan(&[Prereq::Chromedriver], false, true),
            Plan::AskUser {
                packages: vec!["chromium-driver"],
                why: "not running as root"
            }
        );
    }

    #[test]
    fn missing_lists_every_prerequisite_not_found_in_order() {
        let build_tools_only = Findings {
            cmake: Some(PathBuf::from("/usr/bin/cmake")),
            cxx_compiler: Some(PathBuf::from("/usr/bin/c++")),
            libclang: Some(PathBuf::from("/usr/lib/libclang.so")),
            ..Findings::default()
        };
        assert_eq!(
            build_tools_only.missing(Need::Tests),
            vec![Prereq::Chromium, Prereq::Chromedriver]
        );
        // The build alone does not need the browser.
        assert_eq!(build_tools_only.missing(Need::Build), vec![]);
        let browser_only = Findings {
            chromium: Some(PathBuf::from("/usr/bin/chromium")),
            chromedriver: Some(PathBuf::from("/usr/bin/chromedriver")),
            ..Findings::default()
        };
        assert_eq!(
            browser_only.missing(Need::Tests),
            vec![Prereq::Cmake, Prereq::CxxCompiler, Prereq::Libclang]
        );
        assert_eq!(
            browser_only.missing(Need::Build),
            vec![Prereq::Cmake, Prereq::CxxCompiler, Prereq::Libclang]
        );
        assert_eq!(
            Findings::default().missing(Need::Tests),
            Prereq::ALL.to_vec()
        );
    }

    #[test]
    fn every_prerequisite_has_its_own_package() {
        let mut packages: Vec<&str> = Prereq::ALL.iter().map(|p| p.apt_package()).collect();
        packages.sort_unstable();
        packages.dedup();
        assert_eq!(packages.len(), Prereq::ALL.len());
    }

    fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-prereqs-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn find_program_needs_an_executable_file() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch_dir("path");
        let plain = dir.join("g++");
        fs::write(&plain, "").unwrap();
        let path_var = OsString::from(dir.as_os_str());
        assert_eq!(find_program(&["c++", "g++"], Some(&path_var)), None);
        fs::set_permissions(&plain, fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(find_program(&["c++", "g++"], Some(&path_var)), Some(plain));
        assert_eq!(find_program(&["g++"], None), None);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn chromium_is_found_under_either_name() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch_dir("chromium");
        let path_var = OsString::from(dir.as_os_str());
        assert_eq!(find_program(CHROMIUM_NAMES, Some(&path_var)), None);
        let browser = dir.join("chromium-browser");
        fs::write(&browser, "").unwrap();
        fs::set_permissions(&browser, fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(find_program(CHROMIUM_NAMES, Some(&path_var)), Some(browser));
        let debian = dir.join("chromium");
        fs::write(&debian, "").unwrap();
        fs::set_permissions(&debian, fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(find_program(CHROMIUM_NAMES, Some(&path_var)), Some(debian));
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn find_libclang_prefers_libclang_path_and_skips_libclang_cpp() {
        let system = scratch_dir("system");
        fs::write(system.join("libclang-cpp.so.14"), "").unwrap();
        fs::write(system.join("libclang.so.1"), "").unwrap();
        assert_eq!(find_libclang(None, std::slice::from_ref(&system)), None);
        fs::write(system.join("libclang-14.so"), "").unwrap();
        assert_eq!(
            find_libclang(None, std::slice::from_ref(&system)),
            Some(system.join("libclang-14.so"))
        );

        let configured = scratch_dir("configured");
        fs::write(configured.join("libclang.so.1"), "").unwrap();
        assert_eq!(
            find_libclang(
                Some(configured.clone().into_os_string()),
                std::slice::from_ref(&system)
            ),
            Some(configured.join("libclang.so.1"))
        );
        fs::remove_dir_all(system).unwrap();
        fs::remove_dir_all(configured).unwrap();
    }
}
