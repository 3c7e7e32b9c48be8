#!/bin/sh
# /init of the CAN test VM (busybox): vcan0, candump as the independent observer, the driver probe, and
# cansend playing the base: CAN mode, the interface down and up again while the probe sends, then a fall back
# to standby, then CAN mode again.
export PATH=/bin:/sbin:/usr/bin
export LD_LIBRARY_PATH=/usr/local/lib
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t tmpfs tmp /tmp
mount -t devtmpfs dev /dev
for m in can can-raw can-dev vcan; do insmod /modules/$m.ko || echo "VM_ERROR insmod $m"; done
ip link add dev vcan0 type vcan && ip link set up vcan0 || echo "VM_ERROR vcan0"
echo "VM_READY"
candump -L vcan0 > /tmp/dump.log &
DUMP=$!
sleep 0.2
/bin/ranger_vm_probe vcan0 > /tmp/probe.log 2>&1 &
PROBE=$!
base() {  # $1 = control mode byte, $2 = rounds of (0x211, 0x291, 50 ms)
  i=0
  while [ $i -lt $2 ]; do
    cansend vcan0 211#00${1}00F000000000
    cansend vcan0 291#0000
    sleep 0.05
    i=$((i + 1))
  done
}
n=0
while [ ! -e /tmp/probe_ready ] && [ $n -lt 200 ]; do  # the probe's socket is bound (up to 10 s)
  sleep 0.05
  n=$((n + 1))
done
[ -e /tmp/probe_ready ] || echo "VM_ERROR the probe never opened vcan0"
cansend vcan0 221#012C00C8000000B9    # motion state: 0.3 m/s, 0.2 rad/s, steering 0.185 rad
cansend vcan0 361#576400FCFFF10131    # BMS: 87 %, 100 %, 25.2 V, -1.5 A, 30.5 C
cansend vcan0 231#0102030405060708    # light state: not used by the driver -> counted as unknown
cansend vcan0 211#0001                # wrong length -> rejected
base 01 20                            # the base is ready: the probe drives
echo "VM_LINK_DOWN"
ip link set down vcan0                # the bus goes away under the probe while it sends
sleep 0.3
ip link set up vcan0
candump -L vcan0 > /tmp/dump2.log &   # the first candump ends with the interface; a second one watches on
DUMP2=$!
echo "VM_LINK_UP"
sleep 0.1
base 01 20                            # the probe reopened the link and drives again
touch /tmp/cmd_stop                   # the command source goes silent
base 01 10
base 00 6                             # the base falls back to standby (reboot, or the remote takes over)
base 01 6
touch /tmp/probe_stop
wait $PROBE
sleep 0.1
kill $DUMP $DUMP2 2>/dev/null
sleep 0.1
echo "VM_DUMP_BEGIN"
cat /tmp/dump.log
echo "VM_DUMP_SPLIT"
cat /tmp/dump2.log
echo "VM_DUMP_END"
cat /tmp/probe.log
echo "VM_DONE"
poweroff -f
