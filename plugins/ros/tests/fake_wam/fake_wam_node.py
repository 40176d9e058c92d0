#!/usr/bin/env python3
"""A stand-in for Barrett's wam_node (barrett-ros-pkg) in the wam_arm / barrett_hand tests.

Written from the driver's interface (wam_robot/wam_node/src/wam_node.cpp in barrett-ros-pkg:
its topics, services, rates and real-time rules), in another language and sharing nothing with
the client in plugins/ros/src but the message definitions in plugins/ros/barrett (Python classes
generated from them with genpy, directory --types).

What it models:
  /wam/joint_states     sensor_msgs/JointState at --rate Hz (wam_node: 250), names wam_j1..wam_j7,
                        position, velocity, effort (zeros)
  /wam/jnt_pos_cmd      wam_msgs/RTJointPos: while messages keep coming (less than 0.3 s apart) the
                        reference moves toward `joints` at `rate_limits` rad/s (libbarrett's
                        RateLimiter); the first message after a pause only starts real-time mode at
                        the current position (wam_node's updateRT); 0.3 s after the last one the arm
                        holds where it is
  /wam/hold_joint_pos   wam_srvs/Hold: hold the current position (true) / idle (false); like the
                        real node, real-time messages that keep coming afterwards are not followed
  /wam/joint_move       wam_srvs/JointMove: move to the joints at 0.5 rad/s (libbarrett moveTo)
  /wam/go_home          std_srvs/Empty: move to the start position
  /bhand/joint_states   at --hand-rate Hz (wam_node: 5): inner_f1..3, spread, outer_f1..3 (positions only)
  /bhand/open_grasp, close_grasp, open_spread, close_spread (std_srvs/Empty), finger_pos
  (wam_srvs/BHandFingerPos), spread_pos (wam_srvs/BHandSpreadPos); fingers stop at
  --object-angle when closing past it (an object between them)
The arm follows its reference at most --vmax rad/s per joint.

Every command it receives is written to --record as one JSON object per line, flushed at once,
so a test sees exactly what reached the "driver". The test kills the process to simulate a
wam_node that dies mid-motion.
"""
import argparse
import json
import math
import sys
import threading
import time

RT_TIMEOUT = 0.3           # s, wam_node.cpp: rt_msg_timeout
MOVE_SPEED = 0.5           # rad/s, libbarrett's default moveTo velocity
INNER_MAX = 2.44           # rad, BH8 inner link range
OUTER_PER_INNER = 0.84 / 2.44
SPREAD_MAX = math.pi


def toward(value, goal, step):
    return goal if abs(goal - value) <= step else value + math.copysign(step, goal - value)


class Recorder:
    def __init__(self, path):
        self.lock = threading.Lock()
        self.out = open(path, "w")

    def write(self, **entry):
        entry["t"] = time.monotonic()
        with self.lock:
            self.out.write(json.dumps(entry) + "\n")
            self.out.flush()


class Arm:
    def __init__(self, start, vmax):
        self.lock = threading.Lock()
        self.q = list(start)
        self.v = [0.0] * len(start)
        self.home = list(start)
        self.ref = list(start)
        self.vmax = vmax
        self.mode = "hold"           # hold | idle | rt | move
        self.rt_active = False
        self.rt_target = list(start)
        self.rt_limits = [0.0] * len(start)
        self.rt_new = False
        self.rt_cmd, self.rt_cmd_limits = None, None
        self.last_rt = -1e9
        self.move_target = None

    def on_rt(self, joints, limits):
        with self.lock:
            self.rt_cmd, self.rt_cmd_limits = list(joints), list(limits)
            self.rt_new = True
            self.last_rt = time.monotonic()

    def hold(self, on):
        with self.lock:
            self.mode = "hold" if on else "idle"
            self.ref = list(self.q)
            self.move_target = None

    def move_to(self, joints):
        with self.lock:
            self.mode = "move"
            self.move_target = list(joints)

    def step(self, dt):
        with self.lock:
            if time.monotonic() - self.last_rt < RT_TIMEOUT:
                if not self.rt_active:
                    self.rt_active = True
                    self.mode = "rt"
                    self.ref = list(self.q)
                    self.rt_target = list(self.q)
                    self.rt_limits = list(self.rt_cmd_limits)
                    self.rt_new = False
                elif self.rt_new:
                    self.rt_target, self.rt_limits = self.rt_cmd, self.rt_cmd_limits
                    self.rt_new = False
            elif self.rt_active:
                self.rt_active = False
                self.mode = "hold"
                self.ref = list(self.q)
            if self.mode == "rt":
                self.ref = [toward(r, g, abs(l) * dt) for r, g, l in zip(self.ref, self.rt_target, self.rt_limits)]
            elif self.mode == "move" and self.move_target is not None:
                self.ref = [toward(r, g, MOVE_SPEED * dt) for r, g in zip(self.ref, self.move_target)]
            before = list(self.q)
            self.q = [toward(q, r, self.vmax * dt) for q, r in zip(self.q, self.ref)]
            self.v = [(a - b) / dt for a, b in zip(self.q, before)]
            return list(self.q), list(self.v)


class Hand:
    def __init__(self, finger_speed, spread_speed, object_angle):
        self.lock = threading.Lock()
        self.inner = [0.0, 0.0, 0.0]
        self.target = [0.0, 0.0, 0.0]
        self.spread = 0.0
        self.spread_target = 0.0
        self.finger_speed, self.spread_speed = finger_speed, spread_speed
        self.object_angle = object_angle

    def set_fingers(self, radians):
        with self.lock:
            self.target = [min(max(r, 0.0), INNER_MAX) for r in radians]

    def set_spread(self, radians):
        with self.lock:
            self.spread_target = min(max(radians, 0.0), SPREAD_MAX)

    def step(self, dt):
        with self.lock:
            for i in range(3):
                goal = self.target[i]
                if self.object_angle is not None and goal > self.inner[i]:
                    goal = min(goal, max(self.object_angle, self.inner[i]))
                self.inner[i] = toward(self.inner[i], goal, self.finger_speed * dt)
            self.spread = toward(self.spread, self.spread_target, self.spread_speed * dt)
            return list(self.inner), self.spread


def loop(rate, body):
    period = 1.0 / rate
    due = time.monotonic()
    while True:
        due += period
        body(period)
        pause = due - time.monotonic()
        if pause > 0:
            time.sleep(pause)
        else:
            due = time.monotonic()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--types", required=True, help="directory of the genpy classes of wam_msgs, wam_srvs, std_srvs")
    ap.add_argument("--record", required=True)
    ap.add_argument("--rate", type=float, default=250.0)
    ap.add_argument("--hand-rate", type=float, default=5.0)
    ap.add_argument("--start", default="0,-1.5,0,2.5,0,0.5,0", help="joint positions at start, rad")
    ap.add_argument("--vmax", type=float, default=3.0)
    ap.add_argument("--silent", action="store_true", help="advertise /wam/joint_states but never publish it")
    ap.add_argument("--no-hand", action="store_true")
    ap.add_argument("--object-angle", type=float, default=None)
    ap.add_argument("--finger-speed", type=float, default=2.5)
    ap.add_argument("--spread-speed", type=float, default=1.5)
    args = ap.parse_args()

    sys.path.insert(0, args.types)
    import rospy
    from sensor_msgs.msg import JointState
    from std_srvs.srv import Empty, EmptyResponse
    from wam_msgs.msg import RTJointPos
    from wam_srvs.srv import (BHandFingerPos, BHandFingerPosResponse, BHandSpreadPos, BHandSpreadPosResponse, Hold,
                              HoldResponse, JointMove, JointMoveResponse)

    rec = Recorder(args.record)
    arm = Arm([float(x) for x in args.start.split(",")], args.vmax)
    hand = Hand(args.finger_speed, args.spread_speed, args.object_angle)
    rospy.init_node("wam_node", disable_signals=True)

    def on_rt(msg):
        rec.write(topic="jnt_pos_cmd", joints=list(msg.joints), rate_limits=list(msg.rate_limits))
        if len(msg.joints) == 7 and len(msg.rate_limits) == 7:  # wam_node ignores a message of the wrong size
            arm.on_rt(msg.joints, msg.rate_limits)

    def hold(req):
        rec.write(service="hold_joint_pos", hold=bool(req.hold))
        arm.hold(req.hold)
        return HoldResponse()

    def joint_move(req):
        rec.write(service="joint_move", joints=list(req.joints))
        if len(req.joints) != 7:
            return None  # wam_node answers false: the call fails
        arm.move_to(req.joints)
        return JointMoveResponse()

    def go_home(_req):
        rec.write(service="go_home")
        arm.move_to(arm.home)
        return EmptyResponse()

    def hand_service(name, action, response):
        def serve(req):
            radians = getattr(req, "radians", None)
            if radians is None:
                rec.write(service=name)
            else:
                rec.write(service=name, radians=list(radians) if isinstance(radians, (list, tuple)) else radians)
            action(req)
            return response()
        return serve

    # wam_node subscribes with a queue of 1; a longer one here so that the record holds every
    # message that arrived even when this Python process is slow.
    subs = [rospy.Subscriber("/wam/jnt_pos_cmd", RTJointPos, on_rt, queue_size=100, tcp_nodelay=True)]
    services = [rospy.Service("/wam/hold_joint_pos", Hold, hold), rospy.Service("/wam/joint_move", JointMove, joint_move),
                rospy.Service("/wam/go_home", Empty, go_home)]
    wam_pub = rospy.Publisher("/wam/joint_states", JointState, queue_size=1, tcp_nodelay=True)
    names = ["wam_j%d" % i for i in range(1, 8)]

    def arm_tick(dt):
        q, v = arm.step(dt)
        if args.silent:
            return
        m = JointState(name=names, position=q, velocity=v, effort=[0.0] * 7)
        m.header.stamp = rospy.Time.now()
        wam_pub.publish(m)

    threads = [threading.Thread(target=loop, args=(args.rate, arm_tick), daemon=True)]
    if not args.no_hand:
        for name, srv_type, action in [
                ("open_grasp", Empty, lambda r: hand.set_fingers([0.0] * 3)),
                ("close_grasp", Empty, lambda r: hand.set_fingers([INNER_MAX] * 3)),
                ("open_spread", Empty, lambda r: hand.set_spread(0.0)),
                ("close_spread", Empty, lambda r: hand.set_spread(SPREAD_MAX)),
                ("finger_pos", BHandFingerPos, lambda r: hand.set_fingers(list(r.radians))),
                ("spread_pos", BHandSpreadPos, lambda r: hand.set_spread(r.radians))]:
            serve = hand_service(name, action, {Empty: EmptyResponse, BHandFingerPos: BHandFingerPosResponse,
                                                BHandSpreadPos: BHandSpreadPosResponse}[srv_type])
            services.append(rospy.Service("/bhand/" + name, srv_type, serve))
        hand_pub = rospy.Publisher("/bhand/joint_states", JointState, queue_size=1)
        hand_names = ["inner_f1", "inner_f2", "inner_f3", "spread", "outer_f1", "outer_f2", "outer_f3"]

        def hand_physics(dt):
            hand.step(dt)

        def hand_tick(_dt):
            inner, spread = hand.step(0.0)
            m = JointState(name=hand_names, position=inner + [spread] + [OUTER_PER_INNER * a for a in inner])
            m.header.stamp = rospy.Time.now()
            hand_pub.publish(m)

        # The fingers move at 100 Hz; their state goes out at the (slow) hand rate, as wam_node's.
        threads.append(threading.Thread(target=loop, args=(100.0, hand_physics), daemon=True))
        threads.append(threading.Thread(target=loop, args=(args.hand_rate, hand_tick), daemon=True))
    for t in threads:
        t.start()
    print("fake wam_node ready", flush=True)
    while not rospy.is_shutdown():
        time.sleep(0.1)


if __name__ == "__main__":
    main()
