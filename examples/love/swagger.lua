-- swagger.lua: the walker's style, learned by toonamp from two walks made up here on its
-- skeleton: a plain one and the same walk with a swagger (hips that roll and twist more, arms
-- that swing wider and bend more, knees that lift higher, a back that leans back, the head held
-- up). toonamp_style_learn compares the two, rotation by rotation, over their cycles; given to
-- the walker's character (settings.style, with a live settings.style_amount) the difference is
-- laid on whatever clip it plays, here the motion-captured walk.
local ffi = require("ffi")

local Swagger = {}

local RATE, CYCLE, CYCLES = 30, 30, 2  -- keys per second, keys per walk cycle, cycles made
local DEG = math.pi / 180

-- How far each part of the body swings (degrees) in each walk.
local PLAIN = { roll = 3, twist = 4, lean = 0, bob = 2, head = 0, stride = 22, knee = 35, arms = 12, elbow = 10 }
local SWAGGER = { roll = 7, twist = 8, lean = -6, bob = 4, head = -8, stride = 25, knee = 50, arms = 18, elbow = 16 }

local function axis_angle(x, y, z, degrees)
  local s = math.sin(0.5 * degrees * DEG)
  return { x * s, y * s, z * s, math.cos(0.5 * degrees * DEG) }
end

local function multiply(a, b)  -- a · b (b first)
  return {
    a[4] * b[1] + a[1] * b[4] + a[2] * b[3] - a[3] * b[2],
    a[4] * b[2] - a[1] * b[3] + a[2] * b[4] + a[3] * b[1],
    a[4] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[4],
    a[4] * b[4] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
  }
end

-- Each named joint's rotation at phase p (radians; one cycle is 2π) of a walk swinging by `k`.
-- The body walks along +z with y up: a rotation about x swings a limb forward or back.
local POSE = {
  Hips = function(p, k) return multiply(axis_angle(0, 0, 1, k.roll * math.sin(p)), axis_angle(0, 1, 0, k.twist * math.sin(p))) end,
  Spine = function(p, k) return axis_angle(1, 0, 0, k.lean + k.bob * math.cos(2 * p)) end,
  Chest = function(p, k) return axis_angle(0, 1, 0, -k.twist * math.sin(p)) end,
  Head = function(p, k) return axis_angle(1, 0, 0, k.head - k.bob * math.cos(2 * p)) end,
  LeftUpLeg = function(p, k) return axis_angle(1, 0, 0, -k.stride * math.sin(p)) end,
  RightUpLeg = function(p, k) return axis_angle(1, 0, 0, k.stride * math.sin(p)) end,
  LeftLeg = function(p, k) return axis_angle(1, 0, 0, 0.5 * k.knee * (1 + math.cos(p))) end,
  RightLeg = function(p, k) return axis_angle(1, 0, 0, 0.5 * k.knee * (1 - math.cos(p))) end,
  LeftArm = function(p, k) return axis_angle(1, 0, 0, k.arms * math.sin(p)) end,
  RightArm = function(p, k) return axis_angle(1, 0, 0, -k.arms * math.sin(p)) end,
  LeftForeArm = function(p, k) return axis_angle(1, 0, 0, -k.elbow * (1 + 0.5 * math.sin(p))) end,
  RightForeArm = function(p, k) return axis_angle(1, 0, 0, -k.elbow * (1 - 0.5 * math.sin(p))) end,
}

-- A clip of `skeleton` walking in place with swings `k`: CYCLES cycles of CYCLE keys and one more
-- key (the loop's end), the joints POSE does not name at rest. Returns the clip (freed by the
-- garbage collector). Allocates; O(keys · joints).
local function make_walk(T, skeleton, joints, k)
  local C = T.C
  local frames = CYCLES * CYCLE + 1
  local rotations = ffi.new("toonamp_quat[?]", frames * joints.count)
  for f = 0, frames - 1 do
    local p = 2 * math.pi * f / CYCLE
    for j = 0, joints.count - 1 do
      local q = joints.pose[j] and joints.pose[j](p, k) or { 0, 0, 0, 1 }
      local r = rotations[f * joints.count + j]
      r.x, r.y, r.z, r.w = q[1], q[2], q[3], q[4]
    end
  end
  local desc = C.toonamp_default_clip_desc()
  desc.frame_time, desc.frame_count, desc.joint_count, desc.rotations = 1 / RATE, frames, joints.count, rotations
  local out = ffi.new("toonamp_clip*[1]")
  T.check(C.toonamp_clip_create(skeleton, desc, out), "make a walk for the style")
  return ffi.gc(out[0], C.toonamp_clip_destroy)
end

-- Learns the swagger on `skeleton` (a toonamp_skeleton* with the BVH walker's joint names).
-- Returns the style (freed by the garbage collector) and the number of rotations it changes.
-- Allocates; O(keys · joints).
function Swagger.learn(T, skeleton)
  local C = T.C
  local n = ffi.new("size_t[1]")
  T.check(C.toonamp_skeleton_joint_count(skeleton, n), "count the walker's joints")
  local joints = { count = tonumber(n[0]), pose = {} }
  local index = ffi.new("int32_t[1]")
  for name, pose in pairs(POSE) do
    T.check(C.toonamp_skeleton_find_joint(skeleton, name, index), "find the joint " .. name)
    joints.pose[index[0]] = pose
  end
  local plain = make_walk(T, skeleton, joints, PLAIN)
  local swagger = make_walk(T, skeleton, joints, SWAGGER)
  -- The cycles are known (made here): a cycle starts every CYCLE keys.
  local cycles = ffi.new("int32_t[?]", CYCLES + 1)
  for c = 0, CYCLES do cycles[c] = c * CYCLE end
  local settings = C.toonamp_default_style_learn_settings()
  settings.neutral_cycles, settings.neutral_cycle_count = cycles, CYCLES + 1
  settings.stylised_cycles, settings.stylised_cycle_count = cycles, CYCLES + 1
  local out = ffi.new("toonamp_style*[1]")
  T.check(C.toonamp_style_learn(skeleton, plain, swagger, settings, out), "learn the swagger")
  local style = ffi.gc(out[0], C.toonamp_style_destroy)
  T.check(C.toonamp_style_channel_count(style, n), "count the style's channels")
  return style, tonumber(n[0])
end

return Swagger
