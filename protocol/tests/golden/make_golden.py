"""Writes golden_frames.txt: one MAVLink 2 frame per custom message, encoded by pymavlink.

pymavlink is an implementation nobody on this project wrote, so the Rust test that decodes and
re-encodes these frames checks our generated bindings against an independent encoder.

    python -m pymavlink.tools.mavgen --lang=Python3 --wire-protocol=2.0 \
        --output=cybflight.py protocol/mavlink/cybflight.xml
    python protocol/tests/golden/make_golden.py > protocol/tests/golden/golden_frames.txt
"""
import cybflight as d

mav = d.MAVLink(None, srcSystem=1, srcComponent=1)
mav.robust_parsing = True

coeff = lambda base: [base + 0.125 * k for k in range(8)]
messages = [
    d.MAVLink_cyb_trajectory_begin_message(1, 1, 0xA1B2C3D4, 17, 0xDEADBEEF, 2),
    d.MAVLink_cyb_trajectory_request_segment_message(255, 190, 0xA1B2C3D4, 16),
    d.MAVLink_cyb_trajectory_segment_message(
        1, 1, 0xA1B2C3D4, 16, 1.5, coeff(1.0), coeff(-2.0), coeff(0.5), coeff(1.5)
    ),
    d.MAVLink_cyb_trajectory_ack_message(255, 190, 0xA1B2C3D4, 3, 12, 0x01020304),
    d.MAVLink_cyb_controller_status_message(
        123456, 0, 1, 2, 42, 850, 1, 0.0009765625, 12.5, 3.25, 0.5, 0.0625, 5.875, [0.125, -0.25, 0.375], 9
    ),
    d.MAVLink_cyb_estimator_status_message(
        654321, 1, 1, 0b10111,
        [0.0009765625, -0.001953125, 0.00390625], [0.0078125, -0.015625, 0.03125],
        [(i + 1) / 64.0 for i in range(15)], [0.5, 0.25, 1.5, 0.125], 1000, 3, 2, 1,
    ),
    d.MAVLink_cyb_trajectory_progress_message(777, 0xA1B2C3D4, 2, 17, 5, 3.5, 12.25, 0xDEADBEEF),
    d.MAVLink_cyb_controller_variants_message(0b0001, 0b0011, 0b0011, 0, 1, 1),
]
for seq, m in enumerate(messages):
    mav.seq = seq
    frame = m.pack(mav)
    print(m.get_type(), frame.hex())
