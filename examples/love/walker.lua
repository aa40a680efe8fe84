-- walker.lua: a passer-by, the skeletal half of toonamp: a character playing the motion-capture
-- walk assets/clips/walk.bvh (read by libtoonamp_io), amplified every frame: the clip's
-- extremes pushed out by C degrees (exaggeration), planted feet held (foot lock), arms and head
-- swinging behind on springs (follow-through). The game places it; it walks along the floor,
-- drawn side-on as a rounded stick figure, and comes back in on the left after leaving on the
-- right (a teleport: the springs carry on as if nothing jumped).
local ffi = require("ffi")

local Walker = {}
Walker.__index = Walker

Walker.EXAGGERATE = 35  -- C, degrees, when the exaggeration is on (key 5)
local SCALE = 0.6       -- px per clip unit (the clip is in centimetres)
local SPRING_BASES = { "LeftArm", "RightArm", "Head" }
local CLIP = "/assets/clips/walk.bvh"

local function find(C, T, character, name)
  local index = ffi.new("int32_t[1]")
  T.check(C.toonamp_character_find_joint(character, name, index), "find the joint " .. name)
  return index[0]
end

-- A walker whose feet touch `floor` (canvas px), its hips starting at canvas x = `x`, in a
-- screen `width` px wide. Returns nil and why when libtoonamp_io or the clip is not there (the
-- game then plays without it). Reads the clip: O(its size).
function Walker.new(T, root, x, floor, width)
  local IO, err = T.load_io({ root = root })
  if not IO then return nil, err end
  local C = T.C
  local path = root .. CLIP
  local settings = C.toonamp_default_character_settings()
  settings.exaggerate, settings.foot_lock = Walker.EXAGGERATE, true
  local out = ffi.new("toonamp_character*[1]")
  local result = IO.toonamp_character_load(path, nil, nil, settings, out)
  if result ~= C.TOONAMP_OK then
    return nil, "toonamp: " .. path .. ": " .. ffi.string(C.toonamp_last_error())
  end
  local self = setmetatable({ T = T, C = C, floor = floor, width = width }, Walker)
  self.character = ffi.gc(out[0], C.toonamp_character_destroy)

  -- Springs on the arms and the head: they swing behind the walk.
  self.springs = ffi.new("toonamp_spring_chain[?]", #SPRING_BASES)
  for k, name in ipairs(SPRING_BASES) do
    self.springs[k - 1] = C.toonamp_default_spring_chain()
    self.springs[k - 1].base = find(C, T, self.character, name)
    self.springs[k - 1].frequency, self.springs[k - 1].damping = 2.2, 0.3
  end
  settings.springs, settings.spring_count = self.springs, #SPRING_BASES
  T.check(C.toonamp_character_set_settings(self.character, settings), "give the walker springs")
  self.exaggerated = true

  self.count_out, self.time_before, self.time_after = ffi.new("size_t[1]"), ffi.new("double[1]"), ffi.new("double[1]")
  local n = self.count_out
  T.check(C.toonamp_character_joint_count(self.character, n), "count the joints")
  self.joint_count = tonumber(n[0])
  self.parents = ffi.new("int32_t[?]", self.joint_count)
  T.check(C.toonamp_character_read_parents(self.character, self.parents, self.joint_count, n), "read the parents")
  self.matrices = ffi.new("toonamp_mat4[?]", self.joint_count)
  -- Each joint's side, for drawing: Left*, Right*, else the body; an unnamed joint (a BVH End
  -- Site: a bone's tip) is on its parent's side.
  self.side = {}
  local name = ffi.new("const char*[1]")
  for j = 0, self.joint_count - 1 do
    T.check(C.toonamp_character_joint_name(self.character, j, name), "name a joint")
    local text = ffi.string(name[0])
    if text:find("^Left") then self.side[j] = "left"
    elseif text:find("^Right") then self.side[j] = "right"
    elseif text == "" and self.parents[j] >= 0 then self.side[j] = self.side[self.parents[j]]
    else self.side[j] = "body" end
  end
  self.hips = find(C, T, self.character, "Hips")
  self.head = find(C, T, self.character, "Head")

  -- Where the game puts it: along the clip's forward axis (z), loop after loop. The clip walks
  -- `stride` units per loop, then starts again at its origin: the placement goes on by a stride
  -- so the walk goes on.
  self:read()
  self.stride = 0
  self.placement = C.toonamp_default_placement()
  self.origin_x = x - SCALE * self.z[self.hips]
  self:measure_stride()
  return self
end

-- The clip's forward travel per loop: the hips' z at the end of the clip less at its start,
-- measured by playing the walker to its end (held there, not looped), then starting it again.
function Walker:measure_stride()
  local C, T = self.C, self.T
  local duration = ffi.new("double[1]")
  T.check(C.toonamp_character_duration(self.character, duration), "read the walk's length")
  self.duration = duration[0]
  local probe = ffi.new("toonamp_character_settings")
  T.check(C.toonamp_character_get_settings(self.character, probe), "read the settings")
  local start_z = self.z[self.hips]
  local wrap = probe.wrap
  probe.wrap = C.TOONAMP_WRAP_CLAMP
  T.check(C.toonamp_character_set_settings(self.character, probe), "hold the walk's end")
  T.check(C.toonamp_character_step(self.character, self.duration + 1), "step to the walk's end")
  self:read()
  self.stride = self.z[self.hips] - start_z
  T.check(C.toonamp_character_get_settings(self.character, probe), "read the settings")
  probe.wrap = wrap
  T.check(C.toonamp_character_set_settings(self.character, probe), "loop the walk again")
  T.check(C.toonamp_character_reset(self.character), "start the walk")
  self:read()
end

-- Joint positions in model space, from the model matrices (column-major: translation in
-- m[12], m[13], m[14]).
function Walker:read()
  local n = self.count_out
  self.T.check(self.C.toonamp_character_read_model_matrices(self.character, self.matrices, self.joint_count, n),
    "read the walker's pose")
  self.x, self.y, self.z = self.x or {}, self.y or {}, self.z or {}
  for j = 0, self.joint_count - 1 do
    local m = self.matrices[j].m
    self.x[j], self.y[j], self.z[j] = m[12], m[13], m[14]
  end
end

-- Canvas position of joint j now: the clip's z to the right, its y up; the placement added.
function Walker:screen(j)
  return self.origin_x + SCALE * (self.placement.position.z + self.z[j]), self.floor - SCALE * self.y[j]
end

-- Turns the exaggeration off (C = 0: the clip as captured) or on. Allocates nothing.
function Walker:toggle()
  local s = ffi.new("toonamp_character_settings")
  self.T.check(self.C.toonamp_character_get_settings(self.character, s), "read the walker's settings")
  self.exaggerated = not self.exaggerated
  s.exaggerate = self.exaggerated and Walker.EXAGGERATE or 0
  self.T.check(self.C.toonamp_character_set_settings(self.character, s), "set the walker's settings")
  return self.exaggerated
end

-- One fixed step: the placement (a stride on at each loop; back to the left edge when it has
-- left on the right: a teleport), the character's step, the pose read back. No allocation.
function Walker:step(dt)
  local C, T = self.C, self.T
  local time, now = self.time_before, self.time_after
  T.check(C.toonamp_character_time(self.character, time), "read the walk's time")
  local hx = self:screen(self.hips)
  if hx > self.width + 80 then
    self.placement.position.z = self.placement.position.z - (self.width + 160) / SCALE
    T.check(C.toonamp_character_teleport(self.character, self.placement), "bring the walker back")
  end
  T.check(C.toonamp_character_set_placement(self.character, self.placement), "place the walker")
  T.check(C.toonamp_character_step(self.character, dt), "step the walker")
  T.check(C.toonamp_character_time(self.character, now), "read the walk's time")
  if now[0] < time[0] then
    -- The clip looped: its root went back a stride (the character carries its springs over its
    -- own seam); the placement goes on by one, a teleport, so the springs do not feel it either.
    self.placement.position.z = self.placement.position.z + self.stride
    T.check(C.toonamp_character_teleport(self.character, self.placement), "place the walker a stride on")
  end
  self:read()
end

-- The hips' canvas x (for --print).
function Walker:hips_x()
  return (self:screen(self.hips))
end

-- Side-on: the far (left) limbs first and darker, the body, the near (right) limbs, the head.
function Walker:draw(palette)
  local g = love.graphics
  local function pass(side, width)
    g.setLineWidth(width)
    for j = 0, self.joint_count - 1 do
      local p = self.parents[j]
      if p >= 0 and self.side[j] == side and p ~= self.head then
        local x0, y0 = self:screen(p)
        local x1, y1 = self:screen(j)
        g.line(x0, y0, x1, y1)
        g.circle("fill", x1, y1, 0.5 * width)
        g.circle("fill", x0, y0, 0.5 * width)
      end
    end
  end
  local function bones(side, colour, width)  -- an outline, then the limb's colour over it
    g.setColor(palette.outline)
    pass(side, width + 4)
    g.setColor(colour)
    pass(side, width)
  end
  local hx = self:screen(self.hips)
  g.setColor(0.08, 0.02, 0.12, 0.22)
  g.ellipse("fill", hx, self.floor + 3, 30, 6)
  bones("left", palette.far, 9)
  bones("body", palette.near, 12)
  bones("right", palette.near, 9)
  -- The head: a disc between the Head joint and its tip, an eye toward the walk.
  local x0, y0 = self:screen(self.head)
  local x1, y1 = x0, y0 - 10
  for j = 0, self.joint_count - 1 do
    if self.parents[j] == self.head then x1, y1 = self:screen(j) end
  end
  local cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
  g.setColor(palette.outline)
  g.circle("fill", cx, cy, 17)
  g.setColor(palette.near)
  g.circle("fill", cx, cy, 15)
  g.setColor(palette.face)
  g.circle("fill", cx + 7, cy - 2, 2.5)
  g.setLineWidth(1)
end

return Walker
