# A demonstration filmed on video (docs/video.md): `path: null` uses none; set
# `demo.video.path=FILE.mp4` (MP4/H.264, AVI, MOV; filmed side-on) to track its two coloured
# markers, one on the hand (the pivot) and one on the pendulum's tip, into the swing-up's
# t,theta,x at 60 Hz. Exclusive with demo.path; balancing data stay demo.balance_path's.
path: null
# A colour is "#rrggbb" (quote it in an override: "demo.video.hand_color='#2ca02c'") or
# [r, g, b], 0-255: the marker's colour as the camera sees it, hue mostly.
hand_color: "#2ca02c"
tip_color: "#ff7f0e"
marker_distance_m: 0.18  # hand to tip marker: fixes the image's scale only (demo.length_m is L)
start_s: null  # trim: the video's time of the first frame used [s]; null: its start
end_s: null  # trim: of the last [s]; null: its end
# A pixel is a marker's when its hue is within hue_tolerance_deg of the marker's and its
# saturation and brightness are at least these fractions of the marker colour's own: 12° keeps
# orange apart from red and yellow; half the saturation leaves the grey, white and black of a
# room out, half the brightness the brown of a wooden stick or a table (an orange's hue, dark).
hue_tolerance_deg: 12.0
min_saturation: 0.5
min_value: 0.5
min_area_px: 20  # the smallest blob taken for a marker: a few noisy pixels are none
# A marker missing from more than this fraction of the frames (per marker) is refused; fewer
# lost frames are interpolated: 10 % is a 0.3 s gap in a 3 s swing-up at most.
max_lost_fraction: 0.1
# The markers' distance (its 5-95 % range over its median) may vary this much: more means no
# rigid pendulum filmed side-on (a slack string, or a slant that distorts theta too).
max_distance_variation: 0.15
