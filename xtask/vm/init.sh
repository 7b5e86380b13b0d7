#!/bin/busybox sh
# PID 1 of the throwaway VM in which `cargo xtask test` runs the vcan tests
# (xtask/src/image.rs puts this file at /init of the initramfs).
#
# It mounts the kernel file systems, loads the CAN modules, creates and
# raises $VCAN_IFACE, runs the test binaries that /xtask/tests.sh (written
# by the runner) lists, and reports on the serial console:
#   XTASK-VM: ready ...             the tests start (ends the boot timeout)
#   XTASK-VM-RESULT: exit=N         N test binaries failed (0: all passed)
#   XTASK-VM-RESULT: setup-failed   the VM could not be prepared (the
#                                   reason is on the line before)
# then powers off. Should this script die, the kernel panics and, with
# panic=-1 and QEMU's -no-reboot, the VM ends without a result line, which
# the runner reports as a failure.

/bin/busybox --install -s /bin
export PATH=/bin HOME=/tmp TMPDIR=/tmp
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm
# The first echo ends the BIOS's last line, which has no line end.
echo
echo "XTASK-VM: init started, kernel $(uname -r)"

setup_failed() {
    echo "XTASK-VM: setup failed: $*"
    echo "XTASK-VM-RESULT: setup-failed"
    poweroff -f
    exit 1
}

# Defines VCAN_IFACE (exported with REQUIRE_VCAN=1) and vcan_tests().
. /xtask/tests.sh || setup_failed "cannot read /xtask/tests.sh"

for module in can can-raw can-dev vcan; do
    insmod "/xtask/modules/$module.ko" || setup_failed "insmod $module.ko"
done
ip link set lo up
ip link add dev "$VCAN_IFACE" type vcan || setup_failed "ip link add $VCAN_IFACE"
ip link set "$VCAN_IFACE" up || setup_failed "ip link set $VCAN_IFACE up"
echo "XTASK-VM: ready: $VCAN_IFACE is up, $(nproc) CPU(s)"

# run_test PACKAGE DIR EXECUTABLE ARGS...: runs one test binary in its
# package's directory, as `cargo test` does, and counts it if it fails.
failed=0
run_test() {
    package=$1 dir=$2 exe=$3
    shift 3
    echo
    echo "XTASK-VM: Running $package vcan tests ($exe)"
    (cd "$dir" && CARGO_MANIFEST_DIR="$dir" CARGO_PKG_NAME="$package" exec "$exe" "$@")
    status=$?
    if [ "$status" -ne 0 ]; then
        echo "XTASK-VM: $package vcan tests FAILED (exit status $status)"
        failed=$((failed + 1))
    fi
}

vcan_tests
echo "XTASK-VM-RESULT: exit=$failed"
sync
poweroff -f
