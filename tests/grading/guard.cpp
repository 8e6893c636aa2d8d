// The guard around the student's code in a graded test (tests/grading/README.md, "The guard"):
// with LABKIT_GUARD set in its environment, a test program installs a seccomp filter in a
// constructor of priority 102, after the dynamic loader and the verdict channel (101), before
// any ordinary static initialiser (the student's included: grade.py refuses a lab object with
// constructors of a reserved priority). The filter cannot be removed or loosened afterwards.
//
// What it refuses:
//   - exec (execve, execveat), a new process (fork, vfork, clone without CLONE_THREAD; clone3
//     answers ENOSYS, so the C library falls back to clone), ptrace and reading or writing
//     another process's memory, sockets, io_uring: the process is killed (SIGSYS), and grade.py
//     zeroes the task with the cause named. Threads stay allowed.
//   - opening a file for writing or creating one, and removing, renaming, linking or making
//     files and folders: the call fails with EACCES (no graded test writes a file).
//
// LABKIT_GUARD=1: install it, or say on stderr that it could not be installed and go on.
// LABKIT_GUARD=required: install it, or exit 97 (grade.py: "the grader's guard could not be
// installed"), so a grade is never made without it where it is required.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(LABKIT_HAVE_SECCOMP)
#include <seccomp.h>

#include <cerrno>
#include <fcntl.h>
#include <initializer_list>
#include <sched.h>
#endif

namespace {

/// Installs the filter; returns nullptr on success, else what failed.
const char* install_guard() {
#if defined(LABKIT_HAVE_SECCOMP)
    scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
    if (!ctx) return "seccomp_init failed";
    bool ok = true;
    auto rule = [&](uint32_t action, int syscall, unsigned count = 0,
                    scmp_arg_cmp cmp = scmp_arg_cmp{}) {
        // A syscall this architecture does not have is negative: nothing to refuse.
        if (syscall < 0) return;
        int rc = count == 0 ? seccomp_rule_add(ctx, action, syscall, 0)
                            : seccomp_rule_add(ctx, action, syscall, 1, cmp);
        if (rc != 0 && rc != -EDOM) ok = false;
    };
    const uint32_t kill = SCMP_ACT_KILL_PROCESS;
    for (int sc : {SCMP_SYS(execve), SCMP_SYS(execveat), SCMP_SYS(fork), SCMP_SYS(vfork),
                   SCMP_SYS(ptrace), SCMP_SYS(process_vm_readv), SCMP_SYS(process_vm_writev),
                   SCMP_SYS(socket), SCMP_SYS(socketpair), SCMP_SYS(connect), SCMP_SYS(bind),
                   SCMP_SYS(io_uring_setup), SCMP_SYS(kexec_load), SCMP_SYS(mount)})
        rule(kill, sc);
    // clone: threads (CLONE_THREAD) yes, processes no. clone3 keeps its flags in memory, where
    // a filter cannot look: it answers "not supported", and glibc then uses clone.
    rule(kill, SCMP_SYS(clone), 1, SCMP_A0(SCMP_CMP_MASKED_EQ, CLONE_THREAD, 0));
    rule(SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(clone3));
    // Files: read, never write, create, remove or rename.
    const uint32_t deny = SCMP_ACT_ERRNO(EACCES);
    for (unsigned bits :
         {unsigned(O_WRONLY), unsigned(O_RDWR), unsigned(O_CREAT), unsigned(O_TRUNC)}) {
        rule(deny, SCMP_SYS(open), 1, SCMP_A1(SCMP_CMP_MASKED_EQ, bits, bits));
        rule(deny, SCMP_SYS(openat), 1, SCMP_A2(SCMP_CMP_MASKED_EQ, bits, bits));
    }
    rule(SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(openat2));
    for (int sc : {SCMP_SYS(creat), SCMP_SYS(unlink), SCMP_SYS(unlinkat), SCMP_SYS(rename),
                   SCMP_SYS(renameat), SCMP_SYS(renameat2), SCMP_SYS(truncate), SCMP_SYS(mkdir),
                   SCMP_SYS(mkdirat), SCMP_SYS(rmdir), SCMP_SYS(link), SCMP_SYS(linkat),
                   SCMP_SYS(symlink), SCMP_SYS(symlinkat), SCMP_SYS(chmod), SCMP_SYS(fchmodat)})
        rule(deny, sc);
    if (!ok) {
        seccomp_release(ctx);
        return "a seccomp rule was refused";
    }
    int rc = seccomp_load(ctx);
    seccomp_release(ctx);
    return rc == 0 ? nullptr : "seccomp_load failed (seccomp not allowed here?)";
#else
    return "the kit was built without libseccomp (packages.txt: libseccomp-dev)";
#endif
}

__attribute__((constructor(102))) void labkit_install_guard() {
    const char* mode = std::getenv("LABKIT_GUARD");
    if (!mode || !*mode) return;
    const char* failed = install_guard();
    if (!failed) return;
    std::fprintf(stderr, "labkit guard: not installed: %s\n", failed);
    if (std::strcmp(mode, "required") == 0) {
        std::fflush(stderr);
        std::_Exit(97);
    }
}

}  // namespace
