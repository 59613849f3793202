"""Reads a Recording CSV (contracts.md section 2), plain or gzip-compressed,
into per-sensor numpy arrays in SI units, as the peers expect them."""

import csv
import gzip
import io

import numpy as np

G = 9.80665  # m/s^2 per g


def read(path):
    """Returns (metadata dict, {sensor_id: dict(t_ms, gyr_rad_s, acc_m_s2)})."""
    opener = gzip.open if str(path).endswith(".gz") else open
    with opener(path, "rt") as f:
        text = f.read()
    metadata = {}
    lines = text.splitlines()
    body_start = 0
    for i, line in enumerate(lines):
        if line.startswith("#"):
            key, _, value = line[1:].strip().partition("=")
            metadata[key.strip()] = value.strip()
        else:
            body_start = i
            break
    acc_lsb = float(metadata.get("acc_lsb_per_g", 16384))
    gyro_lsb = float(metadata.get("gyro_lsb_per_dps", 131))
    rows = {}
    reader = csv.reader(io.StringIO("\n".join(lines[body_start:])))
    header = next(reader)
    assert header[:3] == ["host_ms", "sensor", "timestamp"], header
    for row in reader:
        if len(row) != 12 or row[0].startswith("#"):
            continue
        try:
            values = [int(v) for v in row[2:11]]
        except ValueError:
            continue  # a damaged line, skipped as the app skips it
        rows.setdefault(row[1], []).append(values)
    sensors = {}
    for sensor, values in rows.items():
        a = np.array(values)
        sensors[sensor] = dict(
            t_ms=a[:, 0],
            acc_m_s2=a[:, 1:4] / acc_lsb * G,
            gyr_rad_s=np.deg2rad(a[:, 4:7] / gyro_lsb),
        )
    return metadata, sensors
