-- walker.lua: a passer-by, the skeletal half of toonamp: a character playing the motion-capture
-- walk assets/clips/walk.bvh (read by libtoonamp_io), amplified every frame: the clip's
-- extremes pushed out by C degrees (exaggeration), a swagger learned from two made-up walks laid
-- on it (style, swagger.lua), planted feet held (foot lock), arms and head swinging behind on
-- springs (follow-through). The game places it; it walks along the floor, drawn side-on as a
-- rounded stick figure, and comes back in on the left after leaving on the right (a teleport:
-- the springs carry on as if nothing jumped). On a key it hops: the character switches to the
-- clip assets/clips/jump.bvh (set_clip) and back to the walk when the hop is over.
--
-- Beside it walks its twin without the style, drawn as a faint ghost: the two differ by what the
-- style does (style_offset, the most any joint of one is from the other's, in px).
local ffi = require("ffi")
local Swagger = require("swagger")

local Walker = {}
Walker.__index = Walker

Walker.EXAGGERATE = 35  -- C, degrees, when the exaggeration is on (key 5)
Walker.STYLE = 1        -- the style's amount when it is on (key 6; - and = change it)
local SCALE = 0.6       -- px per clip unit (the clip is in centimetres)
local SPRING_BASES = { "LeftArm", "RightArm", "Head" }
local CLIP, HOP_CLIP = "/assets/clips/walk.bvh", "/assets/clips/jump.bvh"

local function find(C, T, character, name)
  local index = ffi.new("int32_t[1]")
  T.check(C.toonamp_character_find_joint(character, name, index), "find the joint " .. name)
  return index[0]
end

-- Reads a BVH file (libtoonamp_io): its skeleton and clip, both freed by the garbage collector.
local function load_clip(T, IO, path)
  local C = T.C
  local skeleton, clip = ffi.new("toonamp_skeleton*[1]"), ffi.new("toonamp_clip*[1]")
  if IO.toonamp_clip_load(path, nil, nil, skeleton, clip) ~= C.TOONAMP_OK then
    return nil, nil, "toonamp: " .. path .. ": " .. ffi.string(C.toonamp_last_error())
  end
  return ffi.gc(skeleton[0], C.toonamp_skeleton_destroy), ffi.gc(clip[0], C.toonamp_clip_destroy)
end

-- A walker whose feet touch `floor` (canvas px), its hips starting at canvas x = `x`, in a
-- screen `width` px wide. Returns nil and why when libtoonamp_io or the clips are not there (the
-- game then plays without it). Reads the clips and learns the style: O(their size).
function Walker.new(T, root, x, floor, width)
  local IO, err = T.load_io({ root = root })
  if not IO then return nil, err end
  local C = T.C
  local skeleton, walk, why = load_clip(T, IO, root .. CLIP)
  if not skeleton then return nil, why end
  local _, hop
  _, hop, why = load_clip(T, IO, root .. HOP_CLIP)  -- the same skeleton: its clip fits the walker
  if not hop then return nil, why end
  local self = setmetatable({ T = T, C = C, floor = floor, width = width, walk = walk, hop = hop }, Walker)
  self.style, self.style_channels = Swagger.learn(T, skeleton)

  -- Two characters on the walk: the walker, and its twin without the style (the ghost).
  local settings = C.toonamp_default_character_settings()
  settings.exaggerate, settings.foot_lock = Walker.EXAGGERATE, true
  local out = ffi.new("toonamp_character*[1]")
  T.check(C.toonamp_character_create(skeleton, walk, settings, out), "make the walker")
  self.character = ffi.gc(out[0], C.toonamp_character_destroy)
  T.check(C.toonamp_character_create(skeleton, walk, settings, out), "make the walker's twin")
  self.twin = ffi.gc(out[0], C.toonamp_character_destroy)
  self.characters = { self.character, self.twin }

  -- Springs on the arms and the head: they swing behind the walk.
  self.springs = ffi.new("toonamp_spring_chain[?]", #SPRING_BASES)
  for k, name in ipairs(SPRING_BASES) do
    self.springs[k - 1] = C.toonamp_default_spring_chain()
    self.springs[k - 1].base = find(C, T, self.character, name)
    self.springs[k - 1].frequency, self.springs[k - 1].damping = 2.2, 0.3
  end
  self.exaggerated, self.style_amount, self.style_on = true, Walker.STYLE, true
  self.probe = ffi.new("toonamp_character_settings")
  self:set(function(s, styled)
    s.springs, s.spring_count = self.springs, #SPRING_BASES
    if styled then s.style, s.style_amount = self.style, self.style_amount end
  end)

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
  self.clip_name = "walk"
  self.pose, self.ghost = {}, {}
  self:read()
  self.stride = 0
  self.placement = C.toonamp_default_placement()
  self.origin_x = x - SCALE * self.pose.z[self.hips]
  self:measure_stride()
  return self
end

-- Changes both characters' settings: change(settings, styled) edits them in place (styled: the
-- walker's, not the twin's). Allocates nothing for numbers.
function Walker:set(change)
  for k, character in ipairs(self.characters) do
    self.T.check(self.C.toonamp_character_get_settings(character, self.probe), "read the walker's settings")
    change(self.probe, k == 1)
    self.T.check(self.C.toonamp_character_set_settings(character, self.probe), "set the walker's settings")
  end
end

-- Calls fn(character) for the walker and its twin, checking the result (what: the message).
function Walker:both(fn, what)
  for _, character in ipairs(self.characters) do self.T.check(fn(character), what) end
end

-- The clip's forward travel per loop: the hips' z at the end of the clip less at its start,
-- measured by playing the walker to its end (held there, not looped), then starting it again.
function Walker:measure_stride()
  local C, T = self.C, self.T
  local duration = ffi.new("double[1]")
  T.check(C.toonamp_character_duration(self.character, duration), "read the walk's length")
  self.duration = duration[0]
  local start_z = self.pose.z[self.hips]
  self:set(function(s) s.wrap = C.TOONAMP_WRAP_CLAMP end)
  self:both(function(c) return C.toonamp_character_step(c, self.duration + 1) end, "step to the walk's end")
  self:read()
  self.stride = self.pose.z[self.hips] - start_z
  self:set(function(s) s.wrap = C.TOONAMP_WRAP_LOOP end)
  self:both(C.toonamp_character_reset, "start the walk")
  self:read()
end

-- Joint positions in model space, from the model matrices (column-major: translation in
-- m[12], m[13], m[14]), of the walker (pose) and its twin (ghost); and how far apart they are.
function Walker:read()
  local n = self.count_out
  local offset = 0
  for k, character in ipairs(self.characters) do
    self.T.check(self.C.toonamp_character_read_model_matrices(character, self.matrices, self.joint_count, n),
      "read the walker's pose")
    local to = k == 1 and self.pose or self.ghost
    to.x, to.y, to.z = to.x or {}, to.y or {}, to.z or {}
    for j = 0, self.joint_count - 1 do
      local m = self.matrices[j].m
      to.x[j], to.y[j], to.z[j] = m[12], m[13], m[14]
    end
  end
  for j = 0, self.joint_count - 1 do
    local dy, dz = self.pose.y[j] - self.ghost.y[j], self.pose.z[j] - self.ghost.z[j]
    offset = math.max(offset, SCALE * math.sqrt(dy * dy + dz * dz))
  end
  self.style_offset = offset
end

-- Canvas position of joint j now (of `pose`: the walker's by default): the clip's z to the
-- right, its y up; the placement added.
function Walker:screen(j, pose)
  pose = pose or self.pose
  return self.origin_x + SCALE * (self.placement.position.z + pose.z[j]), self.floor - SCALE * pose.y[j]
end

-- Turns the exaggeration off (C = 0: the clip as captured) or on. Allocates nothing.
function Walker:toggle()
  self.exaggerated = not self.exaggerated
  self:set(function(s) s.exaggerate = self.exaggerated and Walker.EXAGGERATE or 0 end)
  return self.exaggerated
end

-- Turns the style off (amount 0: the walk as captured, and as the ghost walks) or on (key 6), or
-- changes its amount by `by` (keys - and =), within [0, 2]. Live: allocates nothing.
function Walker:toggle_style(by)
  if by then
    self.style_amount = math.max(0, math.min(2, self.style_amount + by))
    self.style_on = true
  else
    self.style_on = not self.style_on
  end
  self:set(function(s, styled)
    if styled then s.style_amount = self.style_on and self.style_amount or 0 end
  end)
  return self.style_on
end

-- The amount the style plays at now.
function Walker:style_now()
  return self.style_on and self.style_amount or 0
end

-- Switches both characters to `clip` (set_clip: from its start, the springs going on) and moves
-- the placement so that the hips stay where they were: hips_z is where they were in the model
-- before the switch. A teleport, so the springs do not feel the clip's own jump.
function Walker:switch(clip, name, hips_z)
  local C = self.C
  self:both(function(c) return C.toonamp_character_set_clip(c, clip) end, "switch the walker's clip")
  self.clip_name = name
  self:read()
  self.placement.position.z = self.placement.position.z + hips_z - self.pose.z[self.hips]
  self:both(function(c) return C.toonamp_character_teleport(c, self.placement) end, "keep the walker in place")
end

-- The walker hops (key 7): the jump clip once, then the walk again. Nothing while it hops.
function Walker:start_hop()
  if self.clip_name == "walk" then self:switch(self.hop, "hop", self.pose.z[self.hips]) end
end

-- One fixed step: the placement (a stride on at each loop; back to the left edge when it has
-- left on the right: a teleport), the characters' step, the pose read back. Allocates nothing
-- but when a hop starts or ends (a new clip).
function Walker:step(dt)
  local C, T = self.C, self.T
  local time, now = self.time_before, self.time_after
  T.check(C.toonamp_character_time(self.character, time), "read the walk's time")
  local hips_z = self.pose.z[self.hips]
  local hx = self:screen(self.hips)
  if hx > self.width + 80 then
    self.placement.position.z = self.placement.position.z - (self.width + 160) / SCALE
    self:both(function(c) return C.toonamp_character_teleport(c, self.placement) end, "bring the walker back")
  end
  self:both(function(c) return C.toonamp_character_set_placement(c, self.placement) end, "place the walker")
  self:both(function(c) return C.toonamp_character_step(c, dt) end, "step the walker")
  T.check(C.toonamp_character_time(self.character, now), "read the walk's time")
  if now[0] < time[0] then
    if self.clip_name == "hop" then
      -- The hop is over: back to the walk, the hips where the hop left them.
      self:switch(self.walk, "walk", hips_z)
      return
    end
    -- The clip looped: its root went back a stride (the character carries its springs over its
    -- own seam); the placement goes on by one, a teleport, so the springs do not feel it either.
    self.placement.position.z = self.placement.position.z + self.stride
    self:both(function(c) return C.toonamp_character_teleport(c, self.placement) end, "place the walker a stride on")
  end
  self:read()
end

-- The hips' canvas x (for --print).
function Walker:hips_x()
  return (self:screen(self.hips))
end

-- Side-on: the far (left) limbs first and darker, the body, the near (right) limbs, the ghost
-- (the twin without the style, thin), the head.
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
  if self:style_now() ~= 0 then  -- the twin without the style, over it: what the style changes
    g.setColor(palette.ghost)
    g.setLineWidth(3)
    for j = 0, self.joint_count - 1 do
      local p = self.parents[j]
      if p >= 0 then
        local x0, y0 = self:screen(p, self.ghost)
        local x1, y1 = self:screen(j, self.ghost)
        g.line(x0, y0, x1, y1)
      end
    end
  end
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
