#!/usr/bin/python3
"""Trains, exports and evaluates graspflow's small bin-picking detector ("binpick_yolo").

A YOLO-style, anchor-based, single-scale (stride 4; --stride 8 for the first design) detector for the binpick_ur10e cell's
eye-in-hand camera ([UR10e-binpick] §3.4-3.5: screws, a lighter and a marker pen in a bin), trained
from scratch on CPU on images rendered by the project's simulator (tools/yolo/make_dataset.sh).

Runs under Debian's /usr/bin/python3 with python3-torch (1.13, CPU) and numpy; nothing else.

  /usr/bin/python3 tools/yolo/train.py --data DIR --minutes 45 --export M.onnx --names M.names
  /usr/bin/python3 tools/yolo/train.py --smoke --export /tmp/smoke.onnx          (CI, < 2 min)
  /usr/bin/python3 tools/yolo/train.py --eval --data DIR --checkpoint C.pt --detections OUT

Input of the ONNX file, W x H (--input; the C++ side must do exactly this; letterbox.cpp is the reference):
  the image scaled by r = min(W / w, H / h) to
  (round(w r), round(h r)) with cv::INTER_AREA (INTER_LINEAR if r > 1), centred on a W x H
  canvas of grey (114, 114, 114) at left = (W - nw) / 2, top = (H - nh) / 2 (integer division),
  then blobFromImage(canvas, 1 / 255.0, {}, {}, swapRB = true): NCHW float in [0, 1], RGB as
  YOLOv5 (training itself runs on BGR canvases; the export swaps the stem's input channels).
Output (YOLOv5's layout): one tensor [1, N, 5 + C], N = GW * GH * A rows, GW = W / stride, GH = H /
  stride (96 x 72 for the shipped 384 x 288 at stride 4; anchor-major: row = a * GW * GH + gy * GW +
  gx), each (cx, cy, w, h, objectness, class_1 .. class_C); cx cy w h in pixels
  of the W x H canvas, objectness and class scores already sigmoid'ed; score = obj * class.
"""
import argparse
import json
import math
import os
import random
import sys
import tempfile
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

# Network input, pixels (--input): 384 x 288 is the 640x480 camera scaled by 0.6 with no padding;
# 320 x 320 (the first models) letterboxed it to 320 x 240 between grey bands. Set by main().
IMG_W, IMG_H = 384, 288
DEFAULT_INPUT = "384x288"


def parse_input(text):
    """'WxH' or 'S' (S x S) -> (W, H); both multiples of 32 (the backbone's stride)."""
    try:
        w, h = (int(v) for v in text.lower().split("x")) if "x" in text.lower() else (int(text),) * 2
    except ValueError:
        sys.exit(f"--input '{text}': give WxH or S, e.g. 384x288")
    if w <= 0 or h <= 0 or w % 32 or h % 32:
        sys.exit(f"--input '{text}': width and height must be positive multiples of 32")
    return w, h


def cache_name(w, h):
    """letterbox.cpp's cache of a set at W x H: letterbox320.* for 320 x 320 (the first sets), else letterbox384x288.*"""
    return f"letterbox{w}" if w == h else f"letterbox{w}x{h}"
STRIDES = (8, 4)   # the one output scale (--stride): 8 (40x40 cells) or 4 (80x80, finer boxes)


# ----------------------------------------------------------------------------------------------
# data

def read_set(folder):
    """Frames of one rendered folder (or of its shards sK/): letterboxed pixels + boxes in canvas px.

    Returns a list of dicts {stem, dir, img (HxWx3 uint8 BGR), chw (the same, 3xHxW), boxes (n x 5: cls cx cy w h in
    canvas pixels), r, left, top, width, height}. The pixels come from letterboxWxH.u8, written by
    letterbox.cpp with OpenCV (the same calls as the C++ detector), so no image codec is needed here.
    """
    name = cache_name(IMG_W, IMG_H)
    dirs = [folder] if os.path.exists(os.path.join(folder, name + ".txt")) else sorted(
        os.path.join(folder, d) for d in os.listdir(folder) if os.path.exists(os.path.join(folder, d, name + ".txt")))
    if not dirs:
        sys.exit(f"{folder}: no {name}.txt (run tools/yolo/make_dataset.sh with INPUT={IMG_W}x{IMG_H})")
    frames = []
    for d in dirs:
        index = [line.split() for line in open(os.path.join(d, name + ".txt")) if line.strip()]
        pixels = np.fromfile(os.path.join(d, name + ".u8"), dtype=np.uint8).reshape(len(index), IMG_H, IMG_W, 3)
        for k, (path, r, left, top) in enumerate(index):
            stem = os.path.splitext(os.path.basename(path))[0]
            cam = json.load(open(os.path.join(d, stem + ".json")))["camera"]
            w, h, r, left, top = cam["width"], cam["height"], float(r), int(left), int(top)
            boxes = []
            lab = os.path.join(d, stem + ".txt")
            for line in open(lab) if os.path.exists(lab) else []:
                c, cx, cy, bw, bh = line.split()[:5]
                boxes.append([int(c), float(cx) * w * r + left, float(cy) * h * r + top, float(bw) * w * r, float(bh) * h * r])
            frames.append(dict(stem=stem, dir=d, img=pixels[k], chw=np.ascontiguousarray(pixels[k].transpose(2, 0, 1)), boxes=np.array(boxes, np.float32).reshape(-1, 5), r=r,
                               left=left, top=top, width=w, height=h))
    return frames


def read_classes(folder):
    for d in [folder] + [os.path.join(folder, s) for s in sorted(os.listdir(folder))]:
        p = os.path.join(d, "classes.txt")
        if os.path.exists(p):
            return [l.strip() for l in open(p) if l.strip()]
    sys.exit(f"{folder}: no classes.txt")


def synthetic_set(n, rng):
    """A few frames of coloured bars on grey for --smoke without a rendered set (CI has no sim data)."""
    frames = []
    for i in range(n):
        img = np.full((IMG_H, IMG_W, 3), 114, np.uint8)
        top = (IMG_H - IMG_W * 3 // 4) // 2       # a 4:3 picture between grey bands, as letterbox.cpp makes it
        img[top:IMG_H - top] = (150, 90, 40)
        boxes = []
        for _ in range(3):
            c = rng.randrange(3)
            bw, bh = rng.choice([(50, 8), (8, 50), (60, 20), (100, 15)])
            x0, y0 = rng.randrange(10, IMG_W - 110), rng.randrange(top + 10, IMG_H - top - 70)
            img[y0:y0 + bh, x0:x0 + bw] = [(160, 160, 160), (30, 30, 220), (230, 230, 230)][c]
            boxes.append([c, x0 + bw / 2, y0 + bh / 2, bw, bh])
        frames.append(dict(stem=f"{i:06d}", dir=None, img=img, chw=np.ascontiguousarray(img.transpose(2, 0, 1)), boxes=np.array(boxes, np.float32), r=IMG_W / 640, left=0, top=top,
                           width=640, height=480))
    return frames


def augment_batch(frames, idx, gen):
    """A batch with augmentation; returns images (B, 3, H, W) float and targets (n, 6: b c cx cy w h).

    Only flips: with the camera's fixed pose any letterbox bands are always at the top and bottom
    (640x480 at 320 x 320 -> rows 0-39 and 280-319; none at 384 x 288), and flips keep them there, so
    the net never sees a layout that inference cannot produce (a 90 deg rotation would put them
    left and right, and turn a 4:3 input 3:4). The parts'
    yaw is already uniform in the renders (--yaw-jitter 180). Photometric: brightness/contrast and a
    per-channel gain (the real cell's light and white balance, [UR10e-binpick] §3.5 rule 2) on the
    picture only, the bands stay at exactly 114 as at inference.
    """
    # Vectorised over the batch (per-image Python work is the bottleneck on 2 shared cores).
    bsz = len(idx)
    imgs = torch.from_numpy(np.stack([frames[i]["chw"] for i in idx]))                       # (B, 3, H, W) uint8
    flip_x = torch.rand(bsz, generator=gen) < 0.5
    flip_y = torch.rand(bsz, generator=gen) < 0.5
    gain = (0.75 + 0.5 * torch.rand(bsz, 1, 1, 1, generator=gen)) * (0.9 + 0.2 * torch.rand(bsz, 3, 1, 1, generator=gen))
    bias = 40 * (torch.rand(bsz, 1, 1, 1, generator=gen) - 0.5)
    out = torch.empty((bsz, 3, IMG_H, IMG_W), dtype=torch.float32)
    inside = torch.zeros((bsz, 1, IMG_H, IMG_W), dtype=torch.bool)
    targets = []
    for b, i in enumerate(idx):
        f = frames[i]
        img = imgs[b]
        bx = torch.from_numpy(f["boxes"]).clone()
        nw, nh = int(round(f["width"] * f["r"])), int(round(f["height"] * f["r"]))
        x0, y0 = f["left"], f["top"]
        dims = []
        if flip_x[b]:                                           # left-right
            dims.append(2)
            bx[:, 1] = IMG_W - bx[:, 1]
            x0 = IMG_W - x0 - nw
        if flip_y[b]:                                           # up-down
            dims.append(1)
            bx[:, 2] = IMG_H - bx[:, 2]
            y0 = IMG_H - y0 - nh
        out[b] = img.flip(dims) if dims else img
        inside[b, :, y0:y0 + nh, x0:x0 + nw] = True
        if len(bx):
            targets.append(torch.cat([torch.full((len(bx), 1), float(b)), bx], 1))
    out = torch.where(inside, ((out - 114) * gain + (114 + bias)).clamp_(0, 255), torch.tensor(114.0))
    t = torch.cat(targets) if targets else torch.zeros((0, 6))
    return out.div_(255.0), t


# ----------------------------------------------------------------------------------------------
# network

class ConvBN(nn.Sequential):
    """conv + batch norm + leaky ReLU(0.1) (YOLOv3's block): LeakyReLU is one cheap op on CPU and
    in OpenCV's DNN; BN is folded into the conv at export."""

    def __init__(self, cin, cout, k=3, s=1):
        super().__init__(nn.Conv2d(cin, cout, k, s, 0 if k == s else k // 2, bias=False), nn.BatchNorm2d(cout), nn.LeakyReLU(0.1, inplace=True))


class Res(nn.Module):
    """1x1 squeeze + 3x3 conv with a skip (darknet-53's residual unit, at half width)."""

    def __init__(self, c):
        super().__init__()
        self.a, self.b = ConvBN(c, c // 2, 1), ConvBN(c // 2, c, 3)

    def forward(self, x):
        return x + self.b(self.a(x))


class Detector(nn.Module):
    """Lean on purpose (~150 M multiply-adds at 320 px: it trains on 2 shared CPU cores): a 4x4
    stride-4 "patchify" stem (the parts are flat, untextured shapes; a 160x160 stage would cost a
    third of the net), a backbone to stride 32 (receptive field for the 13 cm marker pen, ~110 px at
    320) and a top-down path (FPN-like: nearest upsample + concat) back to one stride-8 head, or
    (stride 4, shipped) one step further onto the stem's 80x80 features."""

    def __init__(self, nc, anchors, stride=8):
        super().__init__()
        assert stride in STRIDES, stride
        self.nc, self.na, self.stride, self.grid = nc, len(anchors), stride, (IMG_W // stride, IMG_H // stride)
        self.register_buffer("anchors", torch.tensor(anchors, dtype=torch.float32))  # (A, 2) canvas px
        self.s8 = nn.Sequential(ConvBN(3, 32, 4, 4), ConvBN(32, 48, 3, 2), Res(48))               # 80 -> 40
        self.s16 = nn.Sequential(ConvBN(48, 96, 3, 2), Res(96))                                   # 20x20
        self.s32 = nn.Sequential(ConvBN(96, 128, 3, 2), Res(128), ConvBN(128, 64, 1))             # 10x10
        self.up16 = nn.Sequential(ConvBN(96 + 64, 64, 1), ConvBN(64, 64, 3))                      # 20x20
        self.up8 = nn.Sequential(ConvBN(64 + 48, 32, 1), ConvBN(32, 32, 3))                       # 40x40
        if stride == 4:
            # one more top-down step onto the stem's 80x80 features (32 channels): a screw's box side
            # is ~10 px at 320 px, where a pixel of error costs 0.1 of IoU
            self.up4 = nn.Sequential(ConvBN(32 + 32, 24, 1), ConvBN(24, 24, 3))
        self.head = nn.Conv2d(32 if stride == 8 else 24, self.na * (5 + nc), 1)
        # YOLOv5's bias init (Redmon's "prior"): objectness ~ 8 objects per 320^2 image, classes 1/nc,
        # so the first iterations are not spent unlearning a 0.5 objectness everywhere.
        b = self.head.bias.view(self.na, 5 + nc).detach()
        b[:, 4] = math.log(8 / (self.grid[0] * self.grid[1] * self.na))
        b[:, 5:] = math.log(0.6 / (nc - 0.99))
        self.head.bias = nn.Parameter(b.view(-1).clone())

    def forward(self, x):
        """Raw head output (B, A, GH, GW, 5 + C), pre-sigmoid (GW = W / stride, GH = H / stride)."""
        stem = self.s8[0](x)
        p8 = self.s8[1:](stem)
        p16 = self.s16(p8)
        p32 = self.s32(p16)
        u16 = self.up16(torch.cat([F.interpolate(p32, scale_factor=2.0, mode="nearest"), p16], 1))
        u8 = self.up8(torch.cat([F.interpolate(u16, scale_factor=2.0, mode="nearest"), p8], 1))
        if self.stride == 4:
            u8 = self.up4(torch.cat([F.interpolate(u8, scale_factor=2.0, mode="nearest"), stem], 1))
        p = self.head(u8)
        b, _, h, w = p.shape
        return p.view(b, self.na, 5 + self.nc, h, w).permute(0, 1, 3, 4, 2)


def decode_terms(anchors, nc, stride):
    """Constants that turn sigmoid outputs s (1, N, 5 + C) into YOLOv5's decoded boxes as
    out = s * M + B + s * s * Q (three element-wise ops, which every ONNX reader has):
      cx = (2 s - 0.5 + gx) * stride,  cy likewise           (YOLOv5's centre, [-0.5, 1.5] of a cell)
      w  = (2 s)^2 * anchor_w,          h likewise            (at most 4 x the anchor)
      obj, classes = s."""
    na, k, GW, GH, STRIDE = len(anchors), 5 + nc, IMG_W // stride, IMG_H // stride, stride
    gy, gx = torch.meshgrid(torch.arange(GH, dtype=torch.float32), torch.arange(GW, dtype=torch.float32), indexing="ij")
    M = torch.zeros(na, GH, GW, k)
    B = torch.zeros(na, GH, GW, k)
    Q = torch.zeros(na, GH, GW, k)
    M[..., 0:2] = 2 * STRIDE
    B[..., 0] = (gx - 0.5) * STRIDE
    B[..., 1] = (gy - 0.5) * STRIDE
    for a in range(na):
        Q[a, ..., 2] = 4 * anchors[a, 0]
        Q[a, ..., 3] = 4 * anchors[a, 1]
    M[..., 4:] = 1
    return M.view(1, -1, k), B.view(1, -1, k), Q.view(1, -1, k)


class Exported(nn.Module):
    """The deployed graph: image (1, 3, H, W) -> (1, N, 5 + C) decoded (see the module doc).

    rgb=True (the ONNX file): the input is RGB, as YOLOv5's and graspflow yolo-detect's
    blobFromImage(..., swapRB = true) give it. Training runs on BGR (cv::imread's order, the cache);
    swapping the stem conv's input channels makes the exported net exactly the trained one on RGB."""

    def __init__(self, det, rgb=False):
        super().__init__()
        if rgb:
            import copy
            det = copy.deepcopy(det)
            stem = det.s8[0][0]
            stem.weight.data = stem.weight.data.flip(1).contiguous()
        self.det = det
        M, B, Q = decode_terms(det.anchors, det.nc, det.stride)
        self.register_buffer("M", M)
        self.register_buffer("B", B)
        self.register_buffer("Q", Q)

    def forward(self, x):
        p = self.det(x)
        s = torch.sigmoid(p.reshape(p.shape[0], -1, 5 + self.det.nc))
        return s * self.M + self.B + s * s * self.Q


# ----------------------------------------------------------------------------------------------
# loss

def box_ciou(a, b, eps=1e-7):
    """CIoU (Zheng et al., AAAI 2020) of boxes (n, 4: cx cy w h): IoU - centre distance^2 / enclosing
    diagonal^2 - alpha v, v measuring the aspect-ratio mismatch. Returns (ciou, iou)."""
    ax0, ay0, ax1, ay1 = a[:, 0] - a[:, 2] / 2, a[:, 1] - a[:, 3] / 2, a[:, 0] + a[:, 2] / 2, a[:, 1] + a[:, 3] / 2
    bx0, by0, bx1, by1 = b[:, 0] - b[:, 2] / 2, b[:, 1] - b[:, 3] / 2, b[:, 0] + b[:, 2] / 2, b[:, 1] + b[:, 3] / 2
    inter = (torch.min(ax1, bx1) - torch.max(ax0, bx0)).clamp(0) * (torch.min(ay1, by1) - torch.max(ay0, by0)).clamp(0)
    union = a[:, 2] * a[:, 3] + b[:, 2] * b[:, 3] - inter + eps
    iou = inter / union
    cw, ch = torch.max(ax1, bx1) - torch.min(ax0, bx0), torch.max(ay1, by1) - torch.min(ay0, by0)
    c2 = cw ** 2 + ch ** 2 + eps
    rho2 = (a[:, 0] - b[:, 0]) ** 2 + (a[:, 1] - b[:, 1]) ** 2
    v = (4 / math.pi ** 2) * (torch.atan(b[:, 2] / (b[:, 3] + eps)) - torch.atan(a[:, 2] / (a[:, 3] + eps))) ** 2
    with torch.no_grad():
        alpha = v / (v - iou + (1 + eps))
    return iou - (rho2 / c2 + v * alpha), iou


class YoloLoss:
    """YOLOv5-style loss (Jocher et al., ultralytics/yolov5 v6 "hyp.scratch-low", reimplemented):
    - assignment: a truth goes to every anchor whose w and h are within 4x of its own (anchor_t 4.0),
      in its centre's cell and the two neighbour cells nearest the centre (3 positives per match);
    - box: 1 - CIoU, mean over positives;   objectness: BCE against the (detached) IoU of the
      prediction, over all cells, so the score ranks well-localised boxes first (what AP at IoU 0.7
      rewards);   classes: BCE against one-hot, over positives.
    Gains: YOLOv5's box 0.05, obj 1.0, cls 0.5 with its scaling to one output layer (x 3 / nl),
    320 px (obj x (320/640)^2) and its P3 balance 4.0: box 0.15, obj 3.0; class gain kept at 0.5 (not
    scaled by nc / 80 = 0.04) so that obj x class, the shipped score, is confident for 3 classes."""

    box_gain, obj_gain, cls_gain, anchor_t = 0.15, 3.0, 0.5, 4.0

    def __init__(self, anchors, nc, stride=8):
        self.anchors, self.nc, self.stride = anchors, nc, stride
        # objectness is a mean over all cells: at stride 4 (4x the cells) its gain is 4x, which keeps
        # each cell's weight as at stride 8 (YOLOv5's per-layer balance does the same: 4x per octave)
        self.obj_gain = YoloLoss.obj_gain * (8 / stride) ** 2

    def __call__(self, p, targets):
        bsz, na = p.shape[0], p.shape[1]
        tobj = torch.zeros(p.shape[:4])
        lbox = lcls = torch.zeros(())
        n = 0
        if len(targets):
            t = targets.clone()
            STRIDE, GW, GH = self.stride, IMG_W // self.stride, IMG_H // self.stride
            gxy, gwh = t[:, 2:4] / STRIDE, t[:, 4:6]
            ratio = gwh[:, None, :] / self.anchors[None]                      # (n, A, 2)
            ok = torch.max(ratio, 1 / ratio).max(2).values < self.anchor_t     # (n, A)
            ti, ai = ok.nonzero(as_tuple=True)
            if len(ti):
                g = 0.5
                gxy_m, t_m = gxy[ti], t[ti]
                cells = [torch.zeros_like(gxy_m)]
                frac = gxy_m % 1
                # neighbours: left/up if the centre is in the left/upper half of its cell, else right/down
                for dim in (0, 1):
                    off = torch.zeros_like(gxy_m)
                    off[:, dim] = torch.where(frac[:, dim] < g, -1.0, 1.0)
                    cells.append(off)
                b_all, a_all, gi_all, gj_all, tt_all = [], [], [], [], []
                for off in cells:
                    c = (gxy_m + off).floor().long()
                    keep = (c[:, 0] >= 0) & (c[:, 0] < GW) & (c[:, 1] >= 0) & (c[:, 1] < GH)
                    b_all.append(t_m[keep, 0].long()); a_all.append(ai[keep])
                    gi_all.append(c[keep, 0]); gj_all.append(c[keep, 1]); tt_all.append(t_m[keep])
                b, a, gi, gj, tt = map(torch.cat, (b_all, a_all, gi_all, gj_all, tt_all))
                ps = p[b, a, gj, gi]                                            # (m, 5 + C)
                s = ps.sigmoid()
                pxy = (s[:, :2] * 2 - 0.5 + torch.stack([gi, gj], 1).float()) * STRIDE
                pwh = (s[:, 2:4] * 2) ** 2 * self.anchors[a]
                ciou, _ = box_ciou(torch.cat([pxy, pwh], 1), tt[:, 2:6])
                lbox = (1 - ciou).mean()
                tobj[b, a, gj, gi] = ciou.detach().clamp(0)
                onehot = F.one_hot(tt[:, 1].long(), self.nc).float()
                lcls = F.binary_cross_entropy_with_logits(ps[:, 5:], onehot)
                n = len(b)
        lobj = F.binary_cross_entropy_with_logits(p[..., 4], tobj)
        loss = (self.box_gain * lbox + self.obj_gain * lobj + self.cls_gain * lcls) * bsz
        return loss, dict(box=float(lbox), obj=float(lobj), cls=float(lcls), pos=n)


def kmeans_anchors(frames, k, seed):
    """k anchors from the training boxes: k-means with 1 - IoU of (w, h) as distance (YOLOv2,
    Redmon & Farhadi 2017), deterministic from the seed. Sorted by area for readable logs."""
    wh = torch.from_numpy(np.concatenate([f["boxes"][:, 3:5] for f in frames]))
    gen = torch.Generator().manual_seed(seed)
    cent = wh[torch.randperm(len(wh), generator=gen)[:k]].clone()

    def iou(a, c):
        inter = torch.min(a[:, None, 0], c[None, :, 0]) * torch.min(a[:, None, 1], c[None, :, 1])
        return inter / (a[:, None, 0] * a[:, None, 1] + c[None, :, 0] * c[None, :, 1] - inter)

    for _ in range(100):
        assign = iou(wh, cent).argmax(1)
        new = torch.stack([wh[assign == j].median(0).values if (assign == j).any() else cent[j] for j in range(k)])
        if torch.allclose(new, cent):
            break
        cent = new
    cent = cent[(cent[:, 0] * cent[:, 1]).argsort()]
    fit = iou(wh, cent).max(1).values.mean()
    return cent, float(fit)


# ----------------------------------------------------------------------------------------------
# inference and evaluation

def nms(boxes, scores, thr):
    """Greedy NMS on (n, 4) x0 y0 x1 y1 (no torchvision here)."""
    order = scores.argsort(descending=True)
    keep = []
    while len(order):
        i = order[0]
        keep.append(int(i))
        if len(order) == 1:
            break
        rest = order[1:]
        xx0 = torch.max(boxes[i, 0], boxes[rest, 0]); yy0 = torch.max(boxes[i, 1], boxes[rest, 1])
        xx1 = torch.min(boxes[i, 2], boxes[rest, 2]); yy1 = torch.min(boxes[i, 3], boxes[rest, 3])
        inter = (xx1 - xx0).clamp(0) * (yy1 - yy0).clamp(0)
        area = lambda b: (b[..., 2] - b[..., 0]) * (b[..., 3] - b[..., 1])
        iou = inter / (area(boxes[i]) + area(boxes[rest]) - inter + 1e-9)
        order = rest[iou <= thr]
    return keep


def postprocess(out, conf=0.001, iou=0.6):
    """YOLOv5's post-processing of one decoded output (N, 5 + C): score = obj * best class score,
    score >= conf, then per-class NMS at IoU `iou`. Returns (m, 6): x0 y0 x1 y1 score class (canvas px)."""
    cls_score, cls = (out[:, 5:] * out[:, 4:5]).max(1)
    keep = cls_score >= conf
    out, cls_score, cls = out[keep], cls_score[keep], cls[keep]
    xyxy = torch.cat([out[:, :2] - out[:, 2:4] / 2, out[:, :2] + out[:, 2:4] / 2], 1)
    res = []
    for c in cls.unique():
        m = (cls == c).nonzero(as_tuple=True)[0]
        k = nms(xyxy[m], cls_score[m], iou)
        res.append(torch.cat([xyxy[m][k], cls_score[m][k, None], cls[m][k, None].float()], 1))
    return torch.cat(res) if res else torch.zeros((0, 6))


def average_precision(tp, conf, npos):
    """Area under the precision-recall curve (all-point interpolation, VOC 2010+). Returns
    (AP, precision, recall, tp, fp) with P/R at the whole list given (the caller thresholds)."""
    if npos == 0:
        return float("nan"), float("nan"), float("nan")
    order = np.argsort(-np.asarray(conf), kind="stable")
    tp = np.asarray(tp, np.float64)[order]
    ctp, cfp = np.cumsum(tp), np.cumsum(1 - tp)
    rec = ctp / npos
    prec = ctp / np.maximum(ctp + cfp, 1e-9)
    mrec = np.concatenate([[0], rec, [1]])
    mpre = np.concatenate([[1], prec, [0]])
    for i in range(len(mpre) - 2, -1, -1):
        mpre[i] = max(mpre[i], mpre[i + 1])
    idx = np.nonzero(mrec[1:] != mrec[:-1])[0]
    return float(np.sum((mrec[idx + 1] - mrec[idx]) * mpre[idx + 1]))


def box_iou_xyxy(a, b):
    inter = (np.minimum(a[:, None, 2], b[None, :, 2]) - np.maximum(a[:, None, 0], b[None, :, 0])).clip(0) * \
            (np.minimum(a[:, None, 3], b[None, :, 3]) - np.maximum(a[:, None, 1], b[None, :, 1])).clip(0)
    area = lambda x: (x[:, 2] - x[:, 0]) * (x[:, 3] - x[:, 1])
    return inter / (area(a)[:, None] + area(b)[None, :] - inter + 1e-12)


def evaluate(model, frames, classes, out_dir=None, conf_pr=0.25, nms_iou=0.6, log=print):
    """Detections on the held-out frames, in original image pixels; AP at IoU 0.5 and 0.7 per class,
    precision / recall at score >= conf_pr (eval-detections' default 0.25). Greedy matching by
    descending score, each truth matched once (VOC/COCO rule). Optionally writes NAME.txt files
    "class cx cy w h score" (normalised, as graspflow eval-detections reads)."""
    exp = Exported(model).eval()
    dets, truths = [], []
    t0 = time.time()
    with torch.no_grad():
        for f in frames:
            x = torch.from_numpy(f["img"]).permute(2, 0, 1).float()[None] / 255.0
            d = postprocess(exp(x)[0], iou=nms_iou).numpy()
            # canvas -> original pixels, clipped to the image
            d[:, [0, 2]] = ((d[:, [0, 2]] - f["left"]) / f["r"]).clip(0, f["width"])
            d[:, [1, 3]] = ((d[:, [1, 3]] - f["top"]) / f["r"]).clip(0, f["height"])
            d = d[(d[:, 2] - d[:, 0] >= 1) & (d[:, 3] - d[:, 1] >= 1)]   # boxes clipped away entirely
            g = f["boxes"].copy()
            gt = np.stack([g[:, 0], (g[:, 1] - g[:, 3] / 2 - f["left"]) / f["r"], (g[:, 2] - g[:, 4] / 2 - f["top"]) / f["r"],
                           (g[:, 1] + g[:, 3] / 2 - f["left"]) / f["r"], (g[:, 2] + g[:, 4] / 2 - f["top"]) / f["r"]], 1) \
                if len(g) else np.zeros((0, 5))
            dets.append(d)
            truths.append(gt)
            if out_dir:
                os.makedirs(out_dir, exist_ok=True)
                with open(os.path.join(out_dir, f["stem"] + ".txt"), "w") as fo:
                    for x0, y0, x1, y1, s, c in d:
                        fo.write(f"{int(c)} {(x0 + x1) / 2 / f['width']:.6f} {(y0 + y1) / 2 / f['height']:.6f} "
                                 f"{(x1 - x0) / f['width']:.6f} {(y1 - y0) / f['height']:.6f} {s:.5f}\n")
    ms = 1000 * (time.time() - t0) / max(1, len(frames))
    results = {}
    log(f"held-out set: {len(frames)} images, {ms:.0f} ms per image (torch, 2 threads, incl. NMS)")
    log(f"{'class':8s} {'n':>5s} {'AP@0.5':>7s} {'AP@0.7':>7s} {'P@0.5':>6s} {'R@0.5':>6s} {'P@0.7':>6s} {'R@0.7':>6s}")
    for c, name in enumerate(classes):
        row = {}
        npos = sum(int((t[:, 0] == c).sum()) for t in truths)
        for thr in (0.5, 0.7):
            tp, conf = [], []
            for d, t in zip(dets, truths):
                dc, tc = d[d[:, 5] == c], t[t[:, 0] == c][:, 1:]
                dc = dc[np.argsort(-dc[:, 4], kind="stable")]
                used = np.zeros(len(tc), bool)
                ious = box_iou_xyxy(dc[:, :4], tc) if len(dc) and len(tc) else np.zeros((len(dc), len(tc)))
                for k in range(len(dc)):
                    j = -1
                    if len(tc):
                        cand = np.where(~used, ious[k], -1)
                        j = int(cand.argmax()) if cand.max() >= thr else -1
                    if j >= 0:
                        used[j] = True
                    tp.append(1 if j >= 0 else 0)
                    conf.append(dc[k, 4])
            tp, conf = np.array(tp), np.array(conf)
            ap = average_precision(tp, conf, npos)
            sel = conf >= conf_pr
            ntp = int(tp[sel].sum())
            row[thr] = dict(ap=ap, precision=ntp / max(1, int(sel.sum())), recall=ntp / max(1, npos))
        results[name] = dict(n=npos, **{f"iou{thr}": v for thr, v in row.items()})
        log(f"{name:8s} {npos:5d} {row[0.5]['ap']:7.4f} {row[0.7]['ap']:7.4f} {row[0.5]['precision']:6.3f} "
            f"{row[0.5]['recall']:6.3f} {row[0.7]['precision']:6.3f} {row[0.7]['recall']:6.3f}")
    return results


# ----------------------------------------------------------------------------------------------
# export

def export_onnx(model, path, opset=12):
    """ONNX with the decoding in the graph (YOLOv5's output layout); BN folded (eval mode, constant
    folding). Ops: Conv, LeakyRelu, Add, Concat, Resize (nearest), Reshape, Transpose, Sigmoid, Mul:
    all read by OpenCV 4.6's DNN (checked by check_onnx.cpp)."""
    exp = Exported(model, rgb=True).eval()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with torch.no_grad():
        torch.onnx.export(exp, torch.zeros(1, 3, IMG_H, IMG_W), path, opset_version=opset, input_names=["images"],
                          output_names=["output"], do_constant_folding=True)
    return os.path.getsize(path)


def write_reference(model, frame, work, log):
    """The raw decoded output (N x (5 + C) float32) of the first held-out frame, for check_onnx.cpp's
    comparison of OpenCV's run of the ONNX file with PyTorch's."""
    with torch.no_grad():
        rgb = torch.from_numpy(frame["img"]).permute(2, 0, 1).flip(0).float()[None] / 255.0
        out = Exported(model, rgb=True).eval()(rgb)
    path = os.path.join(work, "reference_output.f32")
    out[0].numpy().astype(np.float32).tofile(path)
    src = os.path.join(frame["dir"], frame["stem"] + ".png") if frame["dir"] else "(synthetic)"
    log(f"reference output of {src} -> {path}")


class EMA:
    """Exponential moving average of the weights and BN statistics (YOLOv5's ModelEMA idea: the
    average of the last few hundred steps is a better model than the last step); the decay ramps
    up as 1 - exp(-it / tau) so the average does not keep the random initialisation."""

    def __init__(self, model, decay=0.998, tau=300):
        import copy
        self.ema = copy.deepcopy(model).eval()
        self.decay, self.tau, self.n = decay, tau, 0
        for p in self.ema.parameters():
            p.requires_grad_(False)

    def update(self, model):
        self.n += 1
        d = self.decay * (1 - math.exp(-self.n / self.tau))
        with torch.no_grad():
            msd = model.state_dict()
            for k, v in self.ema.state_dict().items():
                if v.dtype.is_floating_point:
                    v.mul_(d).add_(msd[k].detach(), alpha=1 - d)


# ----------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", help="make_dataset.sh's output folder (train/ and test/)")
    ap.add_argument("--minutes", type=float, default=50, help="wall-clock budget of the training loop (default 50)")
    ap.add_argument("--iters", type=int, default=0, help="train exactly this many iterations instead (reproduces a run's schedule)")
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--stride", type=int, default=4, choices=STRIDES,
                    help="the output's stride (default 4: 80x80 cells, the shipped model; 8: 40x40, the first design)")
    ap.add_argument("--input", default=DEFAULT_INPUT,
                    help=f"network input WxH (default {DEFAULT_INPUT}, the shipped model; 320: the 320 x 320 letterbox of the first models); "
                         "the set must be letterboxed at it (make_dataset.sh's INPUT)")
    ap.add_argument("--anchors", type=int, default=6, help="anchors per cell (k-means on the training boxes)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--work", default="/tmp/binpick_yolo_work", help="checkpoint and log folder")
    ap.add_argument("--export", help="write the ONNX model here")
    ap.add_argument("--names", help="write the class names here (= the set's classes.txt)")
    ap.add_argument("--detections", help="write the held-out detections here (NAME.txt with scores)")
    ap.add_argument("--nms-iou", type=float, default=0.6)
    ap.add_argument("--smoke", action="store_true", help="a handful of images, 2 iterations, export (CI)")
    ap.add_argument("--eval", action="store_true", help="only evaluate --checkpoint on DATA/test")
    ap.add_argument("--checkpoint", help="checkpoint for --eval (default WORK/last.pt)")
    args = ap.parse_args()
    global IMG_W, IMG_H
    IMG_W, IMG_H = parse_input(args.input)

    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    random.seed(args.seed)
    np.random.seed(args.seed)
    os.makedirs(args.work, exist_ok=True)
    logf = open(os.path.join(args.work, "smoke.log" if args.smoke else "eval.log" if args.eval else "train.log"), "a")

    def log(*a):
        s = " ".join(str(x) for x in a)
        print(s, flush=True)
        logf.write(s + "\n")
        logf.flush()

    log(f"== {time.strftime('%Y-%m-%d %H:%M:%S')} {' '.join(sys.argv)}  (torch {torch.__version__})")

    if args.eval:
        ck = torch.load(args.checkpoint or os.path.join(args.work, "last.pt"))
        IMG_W, IMG_H = ck.get("input", (320, 320))   # the size it was trained at (checkpoints before --input: 320)
        model = Detector(len(ck["classes"]), ck["anchors"], ck.get("stride", 8))
        model.load_state_dict(ck["model"])
        test = read_set(os.path.join(args.data, "test"))
        write_reference(model.eval(), test[0], args.work, log)
        evaluate(model.eval(), test, ck["classes"], args.detections, nms_iou=args.nms_iou, log=log)
        if args.export:
            log(f"exported {args.export}: {export_onnx(model, args.export) / 1e6:.2f} MB")
        return

    if args.smoke:
        if args.data:
            train = read_set(os.path.join(args.data, "train"))[:8]
            classes = read_classes(os.path.join(args.data, "train"))
        else:
            train, classes = synthetic_set(8, random.Random(args.seed)), ["screw", "lighter", "marker"]
        test = train[:4]
    else:
        if not args.data:
            sys.exit("--data is required (or --smoke)")
        t0 = time.time()
        train = read_set(os.path.join(args.data, "train"))
        test = read_set(os.path.join(args.data, "test"))
        classes = read_classes(os.path.join(args.data, "train"))
        log(f"data: {len(train)} train / {len(test)} test frames, {sum(len(f['boxes']) for f in train)} train boxes, "
            f"classes {classes}, loaded in {time.time() - t0:.1f} s")

    anchors, fit = kmeans_anchors(train, args.anchors, args.seed)
    log("anchors (w x h, canvas px): " + ", ".join(f"{w:.0f}x{h:.0f}" for w, h in anchors.tolist()) + f"  (mean best IoU {fit:.3f})")
    model = Detector(len(classes), anchors.tolist(), args.stride)
    log(f"model: {sum(p.numel() for p in model.parameters()) / 1e6:.3f} M parameters, input {IMG_W}x{IMG_H}, output {model.grid[0]}x{model.grid[1]}x{model.na} rows")
    loss_fn = YoloLoss(model.anchors, len(classes), args.stride)
    # AdamW (decoupled decay 0.01, its usual value), none on BN and biases (YOLOv5's parameter
    # groups): a short from-scratch schedule converges much faster with Adam than with SGD.
    decay = [p for n, p in model.named_parameters() if p.ndim == 4]
    no_decay = [p for n, p in model.named_parameters() if p.ndim != 4]
    opt = torch.optim.AdamW([{"params": decay, "weight_decay": 0.01}, {"params": no_decay, "weight_decay": 0}],
                            lr=args.lr, betas=(0.937, 0.999))
    ema = EMA(model)
    gen = torch.Generator().manual_seed(args.seed)

    iters = 2 if args.smoke else args.iters
    budget = args.minutes * 60
    warm = 150 if not args.smoke else 1
    t_start = time.time()
    it, epoch = 0, 0
    model.train()
    done = False
    while not done:
        perm = torch.randperm(len(train), generator=gen).tolist()
        for k in range(0, len(perm) - args.batch + 1 if len(perm) >= args.batch else 1, args.batch):
            idx = perm[k:k + args.batch]
            elapsed = time.time() - t_start
            # schedule by progress: iterations if fixed, else the wall clock (the budget is the contract)
            prog = it / iters if iters else elapsed / budget
            if prog >= 1:
                done = True
                break
            lr = args.lr * (min(1.0, (it + 1) / warm)) * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * prog)))
            for g in opt.param_groups:
                g["lr"] = lr
            imgs, targets = augment_batch(train, idx, gen)
            p = model(imgs)
            loss, parts = loss_fn(p, targets)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            opt.step()
            ema.update(model)
            it += 1
            if it % 50 == 0 or args.smoke or it <= 3:
                log(f"it {it:5d} ep {epoch:3d} {elapsed / 60:5.1f} min lr {lr:.2e} loss {float(loss):.3f} "
                    f"box {parts['box']:.3f} obj {parts['obj']:.4f} cls {parts['cls']:.4f} pos {parts['pos']}")
        epoch += 1
        if args.smoke and it >= iters:
            break
    log(f"trained {it} iterations ({epoch} epochs, batch {args.batch}) in {(time.time() - t_start) / 60:.1f} min "
        f"(reproduce this schedule with --iters {it})")
    final = ema.ema
    torch.save(dict(model=final.state_dict(), anchors=anchors.tolist(), classes=classes, iters=it, stride=args.stride, input=(IMG_W, IMG_H),
                    args=vars(args)),
               os.path.join(args.work, "smoke.pt" if args.smoke else "last.pt"))
    if args.export:
        log(f"exported {args.export}: {export_onnx(final, args.export) / 1e6:.2f} MB")
    if args.names:
        with open(args.names, "w") as f:
            f.write("".join(c + "\n" for c in classes))
    write_reference(final, test[0], args.work, log)
    res = evaluate(final, test, classes, args.detections, nms_iou=args.nms_iou, log=log)
    with open(os.path.join(args.work, "smoke_results.json" if args.smoke else "results.json"), "w") as f:
        json.dump(res, f, indent=1)
    log(f"total {(time.time() - t_start) / 60:.1f} min")


if __name__ == "__main__":
    main()
