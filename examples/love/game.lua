-- game.lua: the game's own rules in plain Lua: the level (floor, walls, two platforms, gems),
-- the jelly's physics (run, crouch-then-jump, gravity, landing) and the scripted input of a
-- reproducible run. toonamp is told where the jelly is and when a jump is coming; it never moves
-- the jelly, it only deforms what is drawn.
local Game = {}
Game.__index = Game

Game.WIDTH, Game.HEIGHT = 960, 540
Game.FLOOR = 440          -- y of the floor's top (canvas px, y down)
Game.RADIUS = 44          -- the jelly's half-size
Game.DT = 1 / 60          -- the fixed step of the game and of every toonamp step

local RUN_SPEED = 380     -- px/s
local GROUND_ACCEL = 2400 -- px/s², toward the run speed
local AIR_ACCEL = 1400
local FRICTION = 2600     -- px/s², to a stop on the ground with no key held
local GRAVITY = 2600
local JUMP_SPEED = 1020   -- px/s at take-off: a 200 px hop
local CUT_SPEED = 460     -- a jump key let go early keeps at most this upward speed
local CROUCH_STEPS = 9    -- steps between the key and the take-off (0.15 s): the anticipation
local WALL_BOUNCE = 0.35  -- of the speed kept (reversed) on hitting a wall

Game.CROUCH_TIME = CROUCH_STEPS * Game.DT

-- Platforms: left, right, top (only their top is solid, as in most platformers).
Game.PLATFORMS = {
  { 150, 330, 335 },
  { 600, 800, 300 },
}
local GEMS = { { 240, 250 }, { 700, 238 }, { 470, 300 }, { 880, 396 }, { 60, 250 } }
local GEM_REACH = 50

-- The scripted run (--frames): keys held over frame ranges (inclusive). The jelly rests, runs
-- right and jumps on the run (landing near frame 100), stops, hops in place (landing near 205),
-- runs back left and jumps onto the left platform, braking in the air (landing near 305), rests
-- there, walks off its right edge and drops to the floor (landing near 385), then rests.
Game.SCRIPT = {
  { 31, 100, "right" },
  { 45, 80, "jump" },
  { 150, 185, "jump" },
  { 240, 275, "left" },
  { 262, 295, "jump" },
  { 280, 292, "right" },
  { 350, 375, "right" },
}

local function approach(value, target, step)
  if value < target then return math.min(value + step, target) end
  return math.max(value - step, target)
end

-- A new game: the jelly at rest on the floor at x = 120, every gem out.
function Game.new()
  local self = setmetatable({}, Game)
  self.start_x, self.start_y = 120, Game.FLOOR - Game.RADIUS
  self:reset()
  return self
end

function Game:reset()
  self.x, self.y, self.vx, self.vy = self.start_x, self.start_y, 0, 0
  self.ground, self.crouch, self.step_count, self.score = true, nil, 0, 0
  self.landings, self.last_landing_speed = 0, 0
  self.gems = {}
  for i, g in ipairs(GEMS) do self.gems[i] = { x = g[1], y = g[2], taken = false } end
end

-- The keys the script holds at `frame` (1-based): {left, right, jump}.
function Game.scripted_input(frame)
  local input = {}
  for _, span in ipairs(Game.SCRIPT) do
    if frame >= span[1] and frame <= span[2] then input[span[3]] = true end
  end
  return input
end

-- The top of the highest surface at or below `bottom` under x (the floor at least).
function Game:surface_below(x, bottom)
  local top = Game.FLOOR
  for _, p in ipairs(Game.PLATFORMS) do
    if x >= p[1] and x <= p[2] and p[3] >= bottom - 0.5 and p[3] < top then top = p[3] end
  end
  return top
end

-- One fixed step of the game. `input`: {left, right, jump (held), jump_pressed}. `jelly` gets the
-- anticipation when a jump starts (the crouch). Returns "landed" on a landing step.
function Game:step(input, jelly)
  local dt = Game.DT
  self.step_count = self.step_count + 1
  local dir = (input.right and 1 or 0) - (input.left and 1 or 0)
  if dir ~= 0 then
    self.vx = approach(self.vx, dir * RUN_SPEED, (self.ground and GROUND_ACCEL or AIR_ACCEL) * dt)
  elseif self.ground then
    self.vx = approach(self.vx, 0, FRICTION * dt)
  end

  -- A jump starts with a crouch: toonamp pulls the jelly back against the coming take-off.
  if input.jump_pressed and self.ground and not self.crouch then
    self.crouch = CROUCH_STEPS
    jelly:anticipate(self.vx, -JUMP_SPEED, Game.CROUCH_TIME)
  end
  if self.crouch then
    self.crouch = self.crouch - 1
    if self.crouch == 0 then
      self.crouch, self.ground, self.vy = nil, false, -JUMP_SPEED
    end
  end
  if not self.ground and not input.jump and self.vy < -CUT_SPEED then self.vy = -CUT_SPEED end

  local event
  self.x = self.x + self.vx * dt
  local left, right = Game.RADIUS + 6, Game.WIDTH - Game.RADIUS - 6
  if self.x < left then self.x, self.vx = left, -WALL_BOUNCE * self.vx end
  if self.x > right then self.x, self.vx = right, -WALL_BOUNCE * self.vx end

  local bottom = self.y + Game.RADIUS
  if self.ground then
    -- Walked off a platform's edge: fall.
    if self:surface_below(self.x, bottom) > bottom + 0.5 then self.ground = false end
  end
  if not self.ground then
    self.vy = self.vy + GRAVITY * dt
    local new_bottom = bottom + self.vy * dt
    local top = self:surface_below(self.x, bottom)
    if self.vy > 0 and new_bottom >= top then
      self.y, self.last_landing_speed, self.vy, self.ground = top - Game.RADIUS, self.vy, 0, true
      self.landings, event = self.landings + 1, "landed"
    else
      self.y = new_bottom - Game.RADIUS
    end
  end

  for _, g in ipairs(self.gems) do
    if not g.taken and (g.x - self.x) ^ 2 + (g.y - self.y) ^ 2 < GEM_REACH ^ 2 then
      g.taken, self.score = true, self.score + 1
    end
  end
  local all = true
  for _, g in ipairs(self.gems) do all = all and g.taken end
  if all then for _, g in ipairs(self.gems) do g.taken = false end end
  return event
end

-- How high the jelly's bottom is above the surface under it (px), for its shadow.
function Game:height_above_ground()
  local bottom = self.y + Game.RADIUS
  return self:surface_below(self.x, bottom) - bottom, self:surface_below(self.x, bottom)
end

return Game
