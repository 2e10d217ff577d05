# Tags, leading zeros and escaped control characters (refused with a location each).
include: [vehicle.yaml, gains.yaml]
name: "tags\u0085"
seed: !!int 3
rates: {inner_hz: 0250, position_hz: !!float "30"}
wind: {"speed_m_s\x00": !!str 2.0}
trajectory: {kind: hover, point_m: [0, 0, 5], duration_s: 1.0}
