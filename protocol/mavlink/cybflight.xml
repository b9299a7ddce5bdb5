<?xml version="1.0"?>
<!--
  Cybflight's MAVLink 2 dialect: the common set plus the messages of a research autopilot that
  tracks polynomial references. Message ids live in 51000-51099 (outside 0-255, outside common's
  ranges and outside every dialect published in the MAVLink repository); command ids in 51100-51199.

  Frames on the wire follow the MAVLink convention everywhere, custom messages included: positions,
  velocities and polynomial coefficients are local NED (x north, y east, z down), body vectors FRD,
  yaw clockwise from north. The vehicle's core is ENU/FLU; cyb_protocol::ned converts, in one place.

  docs/protocol.md documents every message and the sequence of each handshake.
-->
<mavlink>
  <include>common.xml</include>
  <dialect>51</dialect>
  <enums>
    <enum name="CYB_TRAJECTORY_RESULT">
      <description>Result of a trajectory upload, in CYB_TRAJECTORY_ACK.</description>
      <entry value="0" name="CYB_TRAJECTORY_RESULT_ACCEPTED">
        <description>Every segment arrived, the CRC matched and the trajectory is feasible; it is now the loaded trajectory.</description>
      </entry>
      <entry value="1" name="CYB_TRAJECTORY_RESULT_CRC_MISMATCH">
        <description>The CRC-32 of the received segments differs from the one announced in CYB_TRAJECTORY_BEGIN. Nothing was replaced.</description>
      </entry>
      <entry value="2" name="CYB_TRAJECTORY_RESULT_TOO_MANY_SEGMENTS">
        <description>segment_count exceeds the vehicle's capacity (see STATUSTEXT for the limit).</description>
      </entry>
      <entry value="3" name="CYB_TRAJECTORY_RESULT_INFEASIBLE">
        <description>The trajectory exceeds the vehicle's thrust, body-rate or tilt limits; failed_segment names the first segment at fault and STATUSTEXT says which limit.</description>
      </entry>
      <entry value="4" name="CYB_TRAJECTORY_RESULT_BUSY">
        <description>The vehicle is flying a trajectory; uploads are refused until it holds, lands or is disarmed.</description>
      </entry>
      <entry value="5" name="CYB_TRAJECTORY_RESULT_INVALID">
        <description>A field is invalid: zero segments, a non-finite coefficient, a non-positive duration, a total duration over 600 s, or a segment that does not join its predecessor in position, velocity, acceleration or yaw (failed_segment names it).</description>
      </entry>
      <entry value="6" name="CYB_TRAJECTORY_RESULT_CANCELLED">
        <description>The upload was cancelled: by its sender (CYB_TRAJECTORY_BEGIN with its trajectory_id and the cancel flag), by a newer upload, or because a segment did not arrive after every retry.</description>
      </entry>
    </enum>
    <enum name="CYB_TRAJECTORY_FLAGS" bitmask="true">
      <description>Flags of CYB_TRAJECTORY_BEGIN.</description>
      <entry value="1" name="CYB_TRAJECTORY_FLAGS_CANCEL">
        <description>Cancel the upload with this trajectory_id instead of starting one.</description>
      </entry>
      <entry value="2" name="CYB_TRAJECTORY_FLAGS_START_ON_ACCEPT">
        <description>Start flying the trajectory as soon as it is accepted (as MAV_CMD_MISSION_START would).</description>
      </entry>
    </enum>
    <enum name="CYB_TRAJECTORY_STATE">
      <description>State of the vehicle's trajectory slot, in CYB_TRAJECTORY_PROGRESS.</description>
      <entry value="0" name="CYB_TRAJECTORY_STATE_NONE">
        <description>No trajectory is loaded.</description>
      </entry>
      <entry value="1" name="CYB_TRAJECTORY_STATE_LOADED">
        <description>A trajectory is loaded and not being flown.</description>
      </entry>
      <entry value="2" name="CYB_TRAJECTORY_STATE_ACTIVE">
        <description>The loaded trajectory is being flown.</description>
      </entry>
      <entry value="3" name="CYB_TRAJECTORY_STATE_FINISHED">
        <description>The loaded trajectory was flown to its end.</description>
      </entry>
    </enum>
    <enum name="CYB_OUTER_CONTROLLER">
      <description>Outer-loop (position/attitude) controllers the firmware knows; CYB_CONTROLLER_VARIANTS says which are compiled in.</description>
      <entry value="0" name="CYB_OUTER_CONTROLLER_GEOMETRIC">
        <description>Geometric SE(3) tracking with flatness feed-forward (the fallback).</description>
      </entry>
      <entry value="1" name="CYB_OUTER_CONTROLLER_MPCTC">
        <description>Model predictive contour-tracking control.</description>
      </entry>
      <entry value="2" name="CYB_OUTER_CONTROLLER_NMPC">
        <description>Rigid-body nonlinear MPC.</description>
      </entry>
      <entry value="3" name="CYB_OUTER_CONTROLLER_NN">
        <description>Learned policy.</description>
      </entry>
    </enum>
    <enum name="CYB_INNER_CONTROLLER">
      <description>Inner-loop (body-rate) controllers the firmware knows.</description>
      <entry value="0" name="CYB_INNER_CONTROLLER_PID">
        <description>PID body-rate control.</description>
      </entry>
      <entry value="1" name="CYB_INNER_CONTROLLER_INDI">
        <description>Incremental nonlinear dynamic inversion.</description>
      </entry>
    </enum>
    <enum name="CYB_ESTIMATOR">
      <description>State estimators the firmware knows.</description>
      <entry value="0" name="CYB_ESTIMATOR_TRUTH">
        <description>The simulator's true state (SITL diagnostic).</description>
      </entry>
      <entry value="1" name="CYB_ESTIMATOR_ESKF">
        <description>Error-state Kalman filter.</description>
      </entry>
    </enum>
    <enum name="CYB_FALLBACK_REASON">
      <description>Why the outer loop is on its fallback, in CYB_CONTROLLER_STATUS.</description>
      <entry value="0" name="CYB_FALLBACK_REASON_NONE">
        <description>The selected controller is flying.</description>
      </entry>
      <entry value="1" name="CYB_FALLBACK_REASON_NON_FINITE">
        <description>The selected controller produced a non-finite command.</description>
      </entry>
      <entry value="2" name="CYB_FALLBACK_REASON_DIVERGED">
        <description>The selected controller's solver diverged or failed repeatedly.</description>
      </entry>
      <entry value="3" name="CYB_FALLBACK_REASON_OVERRUN">
        <description>The selected controller overran its deadline.</description>
      </entry>
      <entry value="4" name="CYB_FALLBACK_REASON_OTHER">
        <description>The selected controller refused its inputs.</description>
      </entry>
    </enum>
    <enum name="CYB_SOURCE_HEALTH" bitmask="true">
      <description>Estimator input sources that are fresh and passing their gates, in CYB_ESTIMATOR_STATUS.</description>
      <entry value="1" name="CYB_SOURCE_HEALTH_IMU">
        <description>IMU samples are arriving.</description>
      </entry>
      <entry value="2" name="CYB_SOURCE_HEALTH_POSITION">
        <description>Position fixes (MoCap or GNSS) are arriving and being applied.</description>
      </entry>
      <entry value="4" name="CYB_SOURCE_HEALTH_BARO">
        <description>Barometer samples are being applied.</description>
      </entry>
      <entry value="8" name="CYB_SOURCE_HEALTH_MAG">
        <description>Magnetometer samples are being applied.</description>
      </entry>
      <entry value="16" name="CYB_SOURCE_HEALTH_ROTOR_SPEED">
        <description>Rotor-speed feedback (eRPM) is arriving.</description>
      </entry>
    </enum>
    <enum name="CYB_FAULT_KIND">
      <description>Kinds of simulated fault, in CYB_FAULT_INJECT and CYB_FAULT_STATUS (docs/faults.md). Only a SITL injects them; a vehicle on a board refuses with CYB_FAULT_RESULT_UNSUPPORTED.</description>
      <entry value="0" name="CYB_FAULT_KIND_SENSOR_DROPOUT">
        <description>The sensor named by instance (CYB_FAULT_SENSOR) delivers nothing.</description>
      </entry>
      <entry value="1" name="CYB_FAULT_KIND_SENSOR_STUCK">
        <description>The sensor named by instance (CYB_FAULT_SENSOR) repeats its last sample, with fresh times.</description>
      </entry>
      <entry value="2" name="CYB_FAULT_KIND_SENSOR_BIAS">
        <description>magnitude is added to the sensor named by instance (CYB_FAULT_SENSOR): IMU gyro body x [rad/s], position east [m], baro altitude [m], mag body x [gauss], ESC every rotor [rad/s], battery voltage [V].</description>
      </entry>
      <entry value="3" name="CYB_FAULT_KIND_MOTOR">
        <description>Motor instance (1 = rotor index 0) makes magnitude (0 = dead to 1 = healthy) of its thrust.</description>
      </entry>
      <entry value="4" name="CYB_FAULT_KIND_GNSS_JUMP">
        <description>The position source (MoCap or GNSS) steps by magnitude [m] along local axis instance (0 east, 1 north, 2 up).</description>
      </entry>
      <entry value="5" name="CYB_FAULT_KIND_LINK_LOSS">
        <description>The SITL drops every MAVLink byte in and out, for the duration (a link loss until cleared cannot be cleared over that link).</description>
      </entry>
      <entry value="6" name="CYB_FAULT_KIND_WIND_GUST">
        <description>A gust of magnitude [m/s] along local axis instance (0 east, 1 north, 2 up), rising over 0.5 s.</description>
      </entry>
    </enum>
    <enum name="CYB_FAULT_SENSOR">
      <description>The sensors a CYB_FAULT_KIND_SENSOR_* fault hits (its instance).</description>
      <entry value="0" name="CYB_FAULT_SENSOR_IMU">
        <description>IMU.</description>
      </entry>
      <entry value="1" name="CYB_FAULT_SENSOR_POSITION">
        <description>The position source: MoCap or GNSS.</description>
      </entry>
      <entry value="2" name="CYB_FAULT_SENSOR_BARO">
        <description>Barometer.</description>
      </entry>
      <entry value="3" name="CYB_FAULT_SENSOR_MAG">
        <description>Magnetometer.</description>
      </entry>
      <entry value="4" name="CYB_FAULT_SENSOR_ESC">
        <description>ESC rotor-speed telemetry.</description>
      </entry>
      <entry value="5" name="CYB_FAULT_SENSOR_BATTERY">
        <description>Battery monitor.</description>
      </entry>
    </enum>
    <enum name="CYB_FAULT_ACTION">
      <description>What a CYB_FAULT_INJECT asks for.</description>
      <entry value="0" name="CYB_FAULT_ACTION_INJECT">
        <description>Inject the fault in kind, instance, magnitude and duration, starting now.</description>
      </entry>
      <entry value="1" name="CYB_FAULT_ACTION_CLEAR_ALL">
        <description>Remove every fault (the other fields are ignored).</description>
      </entry>
      <entry value="2" name="CYB_FAULT_ACTION_LIST">
        <description>Report the faults held: one CYB_FAULT_STATUS with result LISTED per fault, or one with fault_count 0 (the other fields are ignored).</description>
      </entry>
    </enum>
    <enum name="CYB_FAULT_RESULT">
      <description>The answer in CYB_FAULT_STATUS.</description>
      <entry value="0" name="CYB_FAULT_RESULT_ACCEPTED">
        <description>The fault is injected; the STATUSTEXT that follows describes it.</description>
      </entry>
      <entry value="1" name="CYB_FAULT_RESULT_INVALID">
        <description>A field is out of range (unknown kind, no such sensor, motor or axis, a magnitude beyond its limit) or the fault table is full; a STATUSTEXT says which. Nothing was injected.</description>
      </entry>
      <entry value="2" name="CYB_FAULT_RESULT_CLEARED">
        <description>Every fault was removed; fault_count says how many there were.</description>
      </entry>
      <entry value="3" name="CYB_FAULT_RESULT_LISTED">
        <description>One entry of a list: fault index of fault_count.</description>
      </entry>
      <entry value="4" name="CYB_FAULT_RESULT_UNSUPPORTED">
        <description>This vehicle cannot inject faults (it is not a simulator).</description>
      </entry>
    </enum>
    <enum name="PARAM_TRANSACTION_ACTION">
      <description>What MAV_CMD_PARAM_TRANSACTION does (the number of MAVLink's development.xml).</description>
      <entry value="0" name="PARAM_TRANSACTION_ACTION_START">
        <description>Open a transaction: later PARAM_SETs of this sender are staged, not applied.</description>
      </entry>
      <entry value="1" name="PARAM_TRANSACTION_ACTION_COMMIT">
        <description>Check the staged table as a whole and apply it in one step, or refuse all of it.</description>
      </entry>
      <entry value="2" name="PARAM_TRANSACTION_ACTION_CANCEL">
        <description>Drop the staged values; the live table stays as it is.</description>
      </entry>
    </enum>
    <enum name="PARAM_TRANSACTION_TRANSPORT">
      <description>Which parameter messages a transaction carries (the numbers of MAVLink's development.xml).</description>
      <entry value="0" name="PARAM_TRANSACTION_TRANSPORT_PARAM">
        <description>PARAM_SET and PARAM_VALUE.</description>
      </entry>
      <entry value="1" name="PARAM_TRANSACTION_TRANSPORT_PARAM_EXT">
        <description>PARAM_EXT_SET and PARAM_EXT_VALUE (not served by this vehicle).</description>
      </entry>
    </enum>
    <enum name="MAV_CMD">
      <entry value="51100" name="MAV_CMD_CYB_SELECT_CONTROLLER" hasLocation="false" isDestination="false">
        <description>Select the outer and/or inner controller among those compiled in (CYB_CONTROLLER_VARIANTS). Allowed in flight; the switch is bumpless. Denied with a STATUSTEXT when a variant is not compiled in.</description>
        <param index="1" label="Outer" enum="CYB_OUTER_CONTROLLER">Outer controller, or -1 to keep the current one.</param>
        <param index="2" label="Inner" enum="CYB_INNER_CONTROLLER">Inner controller, or -1 to keep the current one.</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="900" name="MAV_CMD_PARAM_TRANSACTION" hasLocation="false" isDestination="false">
        <description>Change several parameters as one: START, then PARAM_SETs (each echoed with the staged value), then COMMIT applies all of them or none. The number and parameters are those of MAVLink's development.xml.</description>
        <param index="1" label="Action" enum="PARAM_TRANSACTION_ACTION">Start, commit or cancel.</param>
        <param index="2" label="Transport" enum="PARAM_TRANSACTION_TRANSPORT">Message set of the transaction; only PARAM is served.</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
    </enum>
  </enums>
  <messages>
    <message id="51000" name="CYB_TRAJECTORY_BEGIN">
      <description>Ground station to vehicle: start (or cancel) the upload of a piecewise-polynomial trajectory. The vehicle answers with CYB_TRAJECTORY_REQUEST_SEGMENT for segment 0, or with CYB_TRAJECTORY_ACK when it refuses at once.</description>
      <field type="uint8_t" name="target_system">System ID.</field>
      <field type="uint8_t" name="target_component">Component ID.</field>
      <field type="uint32_t" name="trajectory_id">Sender-chosen id of this upload; every later message of the upload carries it.</field>
      <field type="uint16_t" name="segment_count">Number of segments.</field>
      <field type="uint32_t" name="crc32">CRC-32 (ISO-HDLC, as zlib.crc32) over every segment in order: for each, the little-endian bytes of duration and then the 32 coefficients exactly as sent in CYB_TRAJECTORY_SEGMENT.</field>
      <field type="uint8_t" name="flags" enum="CYB_TRAJECTORY_FLAGS" display="bitmask">Flags.</field>
    </message>
    <message id="51001" name="CYB_TRAJECTORY_REQUEST_SEGMENT">
      <description>Vehicle to ground station: send segment seq of the upload. Repeated after a timeout until the segment arrives or the retries run out.</description>
      <field type="uint8_t" name="target_system">System ID.</field>
      <field type="uint8_t" name="target_component">Component ID.</field>
      <field type="uint32_t" name="trajectory_id">Upload id from CYB_TRAJECTORY_BEGIN.</field>
      <field type="uint16_t" name="seq">Index of the segment wanted, from 0.</field>
    </message>
    <message id="51002" name="CYB_TRAJECTORY_SEGMENT">
      <description>Ground station to vehicle: one polynomial segment. Position and yaw are each a polynomial in the segment's local time tau in [0, duration]: p(tau) = sum c[k] tau^k. Positions are local NED [m], yaw [rad] clockwise from north.</description>
      <field type="uint8_t" name="target_system">System ID.</field>
      <field type="uint8_t" name="target_component">Component ID.</field>
      <field type="uint32_t" name="trajectory_id">Upload id from CYB_TRAJECTORY_BEGIN.</field>
      <field type="uint16_t" name="seq">Index of this segment, from 0.</field>
      <field type="float" name="duration" units="s">Duration of the segment.</field>
      <field type="float[8]" name="coeff_x">North coefficients, ascending powers of tau [m/s^k].</field>
      <field type="float[8]" name="coeff_y">East coefficients, ascending powers of tau [m/s^k].</field>
      <field type="float[8]" name="coeff_z">Down coefficients, ascending powers of tau [m/s^k].</field>
      <field type="float[8]" name="coeff_yaw">Yaw coefficients, ascending powers of tau [rad/s^k].</field>
    </message>
    <message id="51003" name="CYB_TRAJECTORY_ACK">
      <description>Vehicle to ground station: the end of an upload. Sent again for a repeated final segment or a repeated CYB_TRAJECTORY_BEGIN of a finished upload, so a lost ACK is recovered by retrying.</description>
      <field type="uint8_t" name="target_system">System ID.</field>
      <field type="uint8_t" name="target_component">Component ID.</field>
      <field type="uint32_t" name="trajectory_id">Upload id from CYB_TRAJECTORY_BEGIN.</field>
      <field type="uint8_t" name="result" enum="CYB_TRAJECTORY_RESULT">Result.</field>
      <field type="uint16_t" name="failed_segment">For INFEASIBLE and INVALID: the first segment at fault; otherwise UINT16_MAX.</field>
      <field type="uint32_t" name="crc32">CRC-32 the vehicle computed over the segments it received (0 when the upload ended before its last segment).</field>
    </message>
    <message id="51010" name="CYB_CONTROLLER_STATUS">
      <description>The flight controllers' state, streamed always.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint8_t" name="outer" enum="CYB_OUTER_CONTROLLER">Selected outer controller.</field>
      <field type="uint8_t" name="inner" enum="CYB_INNER_CONTROLLER">Selected inner controller.</field>
      <field type="uint8_t" name="fallback" enum="CYB_FALLBACK_REASON">Why the fallback flies, NONE when the selected controller does.</field>
      <field type="uint32_t" name="fallback_count">Outer-loop ticks flown on the fallback since boot.</field>
      <field type="uint32_t" name="solve_time_us" units="us">Duration of the last outer-loop update (0 when not measured).</field>
      <field type="uint8_t" name="iterations">Solver iterations of the last update (0 for controllers without a solver).</field>
      <field type="float" name="kkt">KKT residual of the last solve (NaN for controllers without a solver).</field>
      <field type="float" name="cost">Cost of the last solve (NaN for controllers without a solver).</field>
      <field type="float" name="trajectory_time" units="s">Reference time along the active plan.</field>
      <field type="float" name="progress">Fraction of the active plan flown, 0..1.</field>
      <field type="float" name="tracking_error" units="m">Distance from the estimated position to the reference.</field>
      <field type="float" name="thrust" units="N">Commanded collective thrust.</field>
      <field type="float[3]" name="rates" units="rad/s">Commanded body rates, FRD.</field>
      <field type="uint32_t" name="saturated_allocations">Allocations that could not meet the wrench since boot.</field>
    </message>
    <message id="51011" name="CYB_ESTIMATOR_STATUS">
      <description>The estimator's internals, streamed always.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint8_t" name="estimator" enum="CYB_ESTIMATOR">Estimator in use.</field>
      <field type="uint8_t" name="healthy">1 when the estimate is initialised and healthy.</field>
      <field type="uint16_t" name="source_health" enum="CYB_SOURCE_HEALTH" display="bitmask">Inputs that are fresh and passing their gates.</field>
      <field type="float[3]" name="gyro_bias" units="rad/s">Gyroscope bias, FRD.</field>
      <field type="float[3]" name="accel_bias" units="m/s/s">Accelerometer bias, FRD.</field>
      <field type="float[15]" name="std_dev">1-sigma of the 15 error states: position NED [m], velocity NED [m/s], attitude FRD [rad], accelerometer bias FRD [m/s/s], gyroscope bias FRD [rad/s]. NaN when the estimator has no covariance.</field>
      <field type="float[4]" name="test_ratio">Last innovation test ratio (normalised innovation squared over its gate threshold) of the MoCap pose, GNSS, barometer and magnetometer updates, in that order; above 1 means rejected. NaN when none yet.</field>
      <field type="uint32_t" name="position_applied">Position fixes applied since boot.</field>
      <field type="uint32_t" name="position_rejected">Position fixes rejected by the gate since boot.</field>
      <field type="uint32_t" name="baro_rejected">Barometer samples rejected since boot.</field>
      <field type="uint32_t" name="mag_rejected">Magnetometer samples rejected since boot.</field>
    </message>
    <message id="51012" name="CYB_TRAJECTORY_PROGRESS">
      <description>The loaded trajectory and how far it has been flown.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint32_t" name="trajectory_id">Upload id of the loaded trajectory (0 when none or built onboard).</field>
      <field type="uint8_t" name="state" enum="CYB_TRAJECTORY_STATE">State.</field>
      <field type="uint16_t" name="segment_count">Segments of the loaded trajectory.</field>
      <field type="uint16_t" name="segment">Segment being flown.</field>
      <field type="float" name="time" units="s">Time along the trajectory.</field>
      <field type="float" name="duration" units="s">Duration of the trajectory.</field>
      <field type="uint32_t" name="crc32">CRC-32 of the loaded trajectory, as in CYB_TRAJECTORY_BEGIN.</field>
    </message>
    <message id="51013" name="CYB_CONTROLLER_VARIANTS">
      <description>The controllers and estimators compiled into this firmware, and the selected ones. Sent on MAV_CMD_REQUEST_MESSAGE and after every change.</description>
      <field type="uint8_t" name="outer_compiled" display="bitmask">Bit i set: CYB_OUTER_CONTROLLER value i is compiled in.</field>
      <field type="uint8_t" name="inner_compiled" display="bitmask">Bit i set: CYB_INNER_CONTROLLER value i is compiled in.</field>
      <field type="uint8_t" name="estimator_compiled" display="bitmask">Bit i set: CYB_ESTIMATOR value i is compiled in.</field>
      <field type="uint8_t" name="outer" enum="CYB_OUTER_CONTROLLER">Selected outer controller.</field>
      <field type="uint8_t" name="inner" enum="CYB_INNER_CONTROLLER">Selected inner controller.</field>
      <field type="uint8_t" name="estimator" enum="CYB_ESTIMATOR">Estimator in use.</field>
    </message>
    <message id="51020" name="CYB_FAULT_INJECT">
      <description>Ground station to a simulated vehicle: inject a fault, clear them all, or list them (docs/faults.md). Answered by CYB_FAULT_STATUS; every change is also announced by a STATUSTEXT. A vehicle on a board answers CYB_FAULT_RESULT_UNSUPPORTED.</description>
      <field type="uint8_t" name="target_system">System ID.</field>
      <field type="uint8_t" name="target_component">Component ID.</field>
      <field type="uint8_t" name="action" enum="CYB_FAULT_ACTION">Inject, clear all, or list.</field>
      <field type="uint8_t" name="kind" enum="CYB_FAULT_KIND">Kind of fault (INJECT only).</field>
      <field type="uint8_t" name="instance">Which sensor (CYB_FAULT_SENSOR), motor (from 1) or axis (0 east, 1 north, 2 up), by kind; 0 for link loss.</field>
      <field type="float" name="magnitude">How much, by kind (CYB_FAULT_KIND); 0 where unused.</field>
      <field type="float" name="duration" units="s">How long from now; 0 until cleared.</field>
    </message>
    <message id="51021" name="CYB_FAULT_STATUS">
      <description>Vehicle to ground station: the answer to CYB_FAULT_INJECT, or one fault of a list.</description>
      <field type="uint8_t" name="target_system">System ID of the requester.</field>
      <field type="uint8_t" name="target_component">Component ID of the requester.</field>
      <field type="uint8_t" name="result" enum="CYB_FAULT_RESULT">Result.</field>
      <field type="uint8_t" name="kind" enum="CYB_FAULT_KIND">The fault's kind (ACCEPTED, LISTED, and the refused request's for INVALID).</field>
      <field type="uint8_t" name="instance">The fault's instance.</field>
      <field type="float" name="magnitude">The fault's magnitude.</field>
      <field type="float" name="start" units="s">Sim time the fault starts (since boot).</field>
      <field type="float" name="remaining" units="s">Time until the fault ends; -1 until cleared.</field>
      <field type="uint8_t" name="fault_index">Index of this fault in the list (LISTED).</field>
      <field type="uint8_t" name="fault_count">Faults held after the request (before it, for CLEARED).</field>
    </message>
  </messages>
</mavlink>
