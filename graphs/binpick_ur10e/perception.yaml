# binpick_ur10e perception ([UR10e-binpick] §3.4-§3.7): YOLO boxes, the part's axis and picking
# point by Canny + probabilistic Hough inside each box (eq. 4.2's shortest line), head and tail,
# then top grasps where the picking point's ray meets the bin floor (one shot: a predefined height).
description: binpick_ur10e perception - YOLO, orientation, head/tail, grasps
nodes:
  # The 384x288 model (its input read from the file) with test-time flips: the frame, mirrored
  # left-right, up-down and both, in one NMS (4 passes, ~47 ms a frame against ~13): screws'
  # recall at IoU 0.7 0.954 -> 0.966 on the realistic held-out frames (docs/setups/binpick_ur10e.md).
  detector:  {type: yolo_detector, params: {model: ../../plugins/yolo/models/binpick_yolo.onnx,
                                            names: ../../plugins/yolo/models/binpick.names, confidence: 0.4,
                                            flips: lrud}}
  # Eq. 4.2 per class (screw 68 mm, lighter 87 mm, marker 130 mm long); boxes grown by 4 px, as
  # the detector's boxes are about as tight as the parts and cut their long edges. Edges from the
  # colour: the red lighter has the blue bin's grey (83 against 84). Lines of half the length, not
  # eq. 4.2's 0.7: the dark thread breaks a screw's outline on the bin (grey 97 against 84), and
  # the longest line of a screw lying alone there is ~55 % of it (none at 0.7). Pieces of one line
  # up to 12 px apart count as one: the outline breaks where the thread starts (each piece shorter than asked).
  # The lines' direction must fit the box's shape within 10° (each part's widest extent across:
  # a screw's 13 mm head, the lighter's 25 mm, the pen's 19 mm): a screw under another part has
  # that part's long edge in its box, the strongest direction there (mean axis error 2.32° -> 1.45°
  # on 40 frames, docs/setups/binpick_ur10e.md).
  orient:    {type: canny_hough_orientation, params: {object_length_m: 0.068, object_lengths_m: [0.068, 0.087, 0.13],
                                                      length_factor: 0.5, box_margin_px: 4, distance_m: 0.83,
                                                      colour_edges: true, join_gap_px: 12,
                                                      box_fit_deg: 10, object_widths_m: [0.013, 0.025, 0.019]}}
  # The paper's rule (the half with more lines is the thread) is for screws; the pen's head is its
  # dark cap, the lighter's its metal top on the red body: told by shade (with head_busier, the
  # busier half, the pen's head was right about 7 times in 10).
  headtail:  {type: head_tail, params: {head_darker: [marker], head_brighter: [lighter], colour_edges: true}}
  # Parts: screw (shank 8 mm, head 13 mm), lighter (25 x 13 mm), marker (19 mm); their axes lie
  # 5, 6.5 and 9 mm above the floor, the bin floor at z = 0.01 m in base_link. Widths where the
  # jaws hold them (the screw at its shank): the strategy compares the closed width with them.
  # Parts with another part under or between the jaws (opened 1 cm wider than the part, at least
  # 18 mm: the strategy's open_width) come after those with clear jaws (blocked: last; with skip
  # they were never picked: 136 of 160 placed right over the 20 seeded bins, against 140). Parts
  # whose jaws would reach over the bin's walls get no target (keep_in: the bin's inner floor, the
  # station plate; a jaw that came down on the wall stalled the arm). Each part is held at its middle, from its
  # head end (on the station a screw's lines' centre jumped by up to 12 mm between frames, and it
  # went into its socket that much too high or low); where the jaws are blocked there, at its
  # picking point, or up to 3 cm along it either way (the pads 8 mm off a screw's head). On the
  # station (head_known_in: its plate) a part whose head is not told gets no target: the strategy
  # would turn it by a guess (a lighter whose axis ran along one flank had ends of one shade, its
  # axis angle was taken for its head, and it went into the tray head first the wrong way).
  to_grasps: {type: detections_to_grasps, params: {surface_z: 0.01, heights: [0.005, 0.0065, 0.009],
                                                   widths: [0.008, 0.025, 0.019], width_margin: 0, max_width: 0.16,
                                                   jaw_opening_m: 0.018, blocked: last,
                                                   grip_from_head_m: [0.034, 0.044, 0.065],
                                                   grip_slide_m: 0.03, head_clearance_m: [0.008, 0, 0],
                                                   keep_in: [0.42, -0.38, 0.78, -0.12, 0.52, 0.04, 0.68, 0.20],
                                                   head_known_in: [0.52, 0.04, 0.68, 0.20]}}
edges:
  - camera.image -> detector.image
  - camera.image -> orient.image
  - detector.detections -> orient.detections
  - camera.image -> headtail.image
  - orient.detections -> headtail.detections
  - headtail.detections -> to_grasps.detections
  - headtail.confidence -> to_grasps.head_confidence
  - camera.image -> to_grasps.image
