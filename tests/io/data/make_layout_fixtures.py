#!/usr/bin/env python3
"""Writes the hand-made fixtures of the app and dataset layouts (tests/io/data/README.md).

Every channel is a simple function of t so that the tests know the values the reader must
return; the layouts (header names, units, signs, number style) follow the public descriptions
listed in the README. Run from this folder: python3 make_layout_fixtures.py
"""
import math
import os

G0 = 9.80665


def write(path, header, rows):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as out:
        out.write(header + "\n")
        for row in rows:
            out.write(row + "\n")


def e9(v):  # phyphox's number style
    return "%.9E" % v


def spec_force(t):  # the specific force of every phone fixture [m/s²]
    return (0.1 + t, -0.2 + 2 * t, 9.8 - t)


def gyro(t):  # [rad/s]
    return (0.5 + 3 * t, -1.0 + 0.5 * t, 0.25 - 2 * t)


ts = [0.01 * k for k in range(20)]

# phyphox "Acceleration with g", one experiment exported: Raw Data.csv.
write("phyphox_raw_data/Raw Data.csv",
      '"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)","Acceleration z (m/s^2)",'
      '"Absolute acceleration (m/s^2)"',
      [",".join(e9(v) for v in (t, *spec_force(t), math.hypot(*spec_force(t)))) for t in ts])

# phyphox "Linear Acceleration" (gravity removed).
write("phyphox_linear/Raw Data.csv",
      '"Time (s)","Linear Acceleration x (m/s^2)","Linear Acceleration y (m/s^2)",'
      '"Linear Acceleration z (m/s^2)","Absolute acceleration (m/s^2)"',
      [",".join(e9(v) for v in (t, 0.1 + t, -0.2 + 2 * t, -t, math.hypot(0.1 + t, -0.2 + 2 * t, t)))
       for t in ts])

# phyphox-style names with g and deg/s (a phyphox experiment exporting in those units).
write("phyphox_style_g_deg_s.csv",
      '"Time (s)","Acceleration x (g)","Acceleration y (g)","Acceleration z (g)",'
      '"Gyroscope x (deg/s)","Gyroscope y (deg/s)","Gyroscope z (deg/s)"',
      [",".join(e9(v) for v in (t, 0.01 + 0.1 * t, -0.02, 1.0 - 0.1 * t,
                                10 + 30 * t, -5.0, 2.5 - 20 * t)) for t in ts])

# EuRoC MAV / ASL dataset format: mav0/imu0/data.csv, 200 Hz, epoch ns, gyro before acc.
t0_ns = 1403636579758555392
write("euroc/mav0/imu0/data.csv",
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]",
      ["%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g" % (
          t0_ns + 5_000_000 * k, -0.099 + 0.1 * (0.005 * k), 0.14, 0.02 - 0.005 * k,
          8.1 + 0.005 * k, -1.9, -3.2 + 2 * 0.005 * k) for k in range(20)])

# Accel_X-style logger names: acceleration without a unit (in g), gyroscope in dps.
write("accel_x_style.csv",
      "Time (ms),Accel_X,Accel_Y,Accel_Z,Gyro_X_dps,Gyro_Y_dps,Gyro_Z_dps",
      ["%d,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f" % (
          1000 + 10 * k, 0.02 + 0.001 * k, -0.01, 0.99 - 0.001 * k, 1.5 + 0.1 * k, -0.5, 0.25)
       for k in range(20)])

# MPU6050 Arduino log (AccX in g, GyroX in deg/s, Time = millis()): no units in the names.
write("mpu6050_accx.csv",
      "Time,AccX,AccY,AccZ,GyroX,GyroY,GyroZ",
      ["%d,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f" % (
          5000 + 10 * k, -0.012 + 0.001 * k, 0.004, 1.003, 0.5 + 0.05 * k, -1.25, 0.0)
       for k in range(20)])

# Per-sensor file "timestamps,x,y,z" (epoch ns), named after its sensor.
write("per_sensor/gyro.csv", "timestamps,x,y,z",
      ["%d,%.9g,%.9g,%.9g" % (1698765432000000000 + 10_000_000 * k, *gyro(0.01 * k))
       for k in range(20)])

# Sensor Logger on iOS, "Standardise Units & Frames" off: Accelerometer.csv (user acceleration)
# and Gravity.csv in m/s² with iOS' sign (the opposite of the specific force), different clocks.
gravity_android = lambda t: (0.0, 0.5 * t, 9.8 - 0.5 * t)
linear_android = lambda t: tuple(f - g for f, g in zip(spec_force(t), gravity_android(t)))
epoch = 1698765432000000000


def logger_rows(times, fn, sign=1.0):
    rows = []
    for t in times:
        x, y, z = (sign * v for v in fn(t))
        rows.append("%d,%.6f,%r,%r,%r" % (epoch + round(t * 1e9), t, z, y, x))
    return rows


header = "time,seconds_elapsed,z,y,x"
write("sensor_logger_ios/Accelerometer.csv", header, logger_rows(ts, linear_android, -1.0))
write("sensor_logger_ios/Gravity.csv", header,
      logger_rows([0.005 + 0.01 * k for k in range(20)], gravity_android, -1.0))
write("sensor_logger_ios/Gyroscope.csv", header,
      logger_rows([0.003 + 0.01 * k for k in range(20)], gyro))
write("sensor_logger_ios/Metadata.csv",
      "version,device name,recording epoch time,recording time,recording timezone,platform,"
      "appVersion,device id,sensors,sampleRateMs,standardisation,platform version",
      ["3,iPhone,1698765432000,2023-10-31_15-17-12,Europe/Stockholm,ios,1.30.0,"
       "0D5E0E9C-0000-4000-8000-000000000000,Accelerometer|Gravity|Gyroscope,10|10|10,false,17.0"])

# Sensor Logger on iOS without standardising: AccelerometerUncalibrated.csv in g, iOS' sign.
write("sensor_logger_uncalibrated/AccelerometerUncalibrated.csv", header,
      logger_rows(ts, lambda t: tuple(v / G0 for v in spec_force(t)), -1.0))
write("sensor_logger_uncalibrated/Gyroscope.csv", header,
      logger_rows([0.003 + 0.01 * k for k in range(20)], gyro))


# iOS CoreMotion device motion (mPower / mhealthtools' CMDeviceMotion fields), one row a sample.
# Row 0 is a real ResearchKit sample (README); the others rotate the device about a fixed axis,
# at rest for rows 1-5, with the gravity vector in the device frame g_d = R(q)^T (0, 0, -1).
def rot(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


real = dict(t=23693.64129112499712,
            q=(0.8165446439237274624, 0.5740528088967228416, 0.0609771140960272896,
               -0.00009291811398977849344),
            w=(-0.02606136165559291904, -0.02979453653097152512, -0.02649024501442909184),
            u=(-0.016878303140401840128, -0.006516824010759591936, 0.06510348618030548992),
            g=(0.09968775510787964928, -0.937468171119689728, -0.3334903419017792512))
rows = []
axis = (1 / math.sqrt(1.25), 0.5 / math.sqrt(1.25), 0.0)
for k in range(20):
    if k == 0:
        s = real
    else:
        t = 0.01 * k
        angle = 0.3 + (0.0 if k <= 5 else 0.5 * (t - 0.05))
        rate = 0.0 if k <= 5 else 0.5
        q = (math.cos(angle / 2), *(a * math.sin(angle / 2) for a in axis))
        r = rot(q)
        g = tuple(-r[2][i] for i in range(3))  # R^T (0, 0, -1)
        u = (0.0, 0.0, 0.0) if k <= 5 else (0.01 * math.sin(20 * t), -0.02 * t, 0.005)
        s = dict(t=real["t"] + t, q=q, w=tuple(rate * a for a in axis), u=u, g=g)
    rows.append(",".join("%.17g" % v for v in (s["t"], *s["q"], *s["w"], *s["u"], *s["g"])))
write("coremotion_device_motion.csv",
      "timestamp,attitude_w,attitude_x,attitude_y,attitude_z,gyro_x_rad_s,gyro_y_rad_s,"
      "gyro_z_rad_s,user_acc_x_g,user_acc_y_g,user_acc_z_g,gravity_x_g,gravity_y_g,gravity_z_g",
      rows)
