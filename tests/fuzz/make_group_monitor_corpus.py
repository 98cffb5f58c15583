#!/usr/bin/env python3
"""Writes the seed corpus of the `group_monitor` fuzz target (run once by hand:
python3 tests/fuzz/make_group_monitor_corpus.py tests/fuzz/corpus/group_monitor). The bytes
follow fuzz_group_monitor.cpp's decoding: group, aligner (buffer, timeout, stale, max ahead),
then operations (op % 10: 0-1 sample, 2-4 whole epochs, 5 clock, 6 loss, 7 restore, 8 clear,
9 new strategy)."""
import os
import struct
import sys

AUX, GLR, IMU = 0, 1, 2


def header(group):
    return bytes([group, 15, 49, 199]) + struct.pack('<H', 1000)


def epochs(count, faulty=255, bias=0, skip=255, scale=0):
    # faulty/skip are taken modulo n+1 / n+4 by the harness: 255 % 6 = 3 for 5 channels, so
    # pick explicit values per group below
    return bytes([2, count - 1, faulty, bias & 0xff, scale, skip])


def sample(channel_byte, how, value_kind, extra=b''):
    return bytes([0, channel_byte, how, value_kind]) + extra + bytes([0, 1])


def main(out):
    os.makedirs(out, exist_ok=True)
    seeds = {}
    # aux_sensor: 5 channels; faulty 5 = none, skip 8 = none
    healthy = epochs(64, 5, 0, 8) * 2
    seeds['aux_healthy_then_step_ch2'] = header(AUX) + healthy + epochs(64, 2, 100, 8) * 3
    seeds['aux_nan_inf_loss_restore_clear'] = (
        header(AUX) + healthy + sample(1, 0, 0) + sample(2, 0, 1, b'\x01') + sample(3, 0, 2, b'\x00') +
        bytes([6, 1, 0]) + epochs(30, 5, 0, 2) + bytes([7, 2, 1, 9]) + epochs(20, 5, 0, 8) +
        bytes([8, 1]) + bytes([5, 0xff, 0x20]) + epochs(20, 5, 0, 8) + bytes([9, 0]))
    # parity_glr: 5 channels as well
    seeds['glr_healthy_then_step_ch0'] = header(GLR) + epochs(64, 5, 0, 8) * 20 + epochs(64, 0, 40, 8) * 4
    # quadrotor_mimu: 12 channels; faulty 12 = none, skip 15 = none
    imu_healthy = epochs(64, 12, 0, 15) * 20
    seeds['imu_healthy_then_step_ch4'] = header(IMU) + imu_healthy + epochs(64, 4, 100, 15, 7) * 3
    seeds['imu_unit_missing_out_of_order'] = (
        header(IMU) + imu_healthy + epochs(40, 12, 0, 6) + sample(5, 0x81, 5, struct.pack('<Q', 3) + b'\x10\x00') +
        sample(13, 0, 5, b'\x00\x00') + bytes([6, 7, 1]) + epochs(20, 12, 0, 15))
    for name, data in seeds.items():
        with open(os.path.join(out, name), 'wb') as f:
            f.write(data)
        print(name, len(data))


if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else 'tests/fuzz/corpus/group_monitor')
