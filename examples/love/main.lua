-- Jelly jump: a LÖVE 11.4 game whose jelly gets its juice from libtoonamp through LuaJIT's FFI.
--
--   love examples/love                                   play (arrow keys, space)
--   love examples/love --frames N --screenshot OUT.png   N scripted frames at dt = 1/60, the last
--                                                        one saved as OUT.png, exit 0
--   ... --print                                          one line of numbers per frame on stdout
--
-- The game moves the jelly itself (game.lua); toonamp squashes it on landing, stretches it in
-- flight, crouches it before a jump (anticipation), wobbles it as it settles (follow-through) and
-- draws trails behind it at speed (staging). Behind it a skeletal passer-by (walker.lua) plays an
-- exaggerated motion-capture walk with a learned swagger, and hops on a key. See README.md.
local Game = require("game")
local Jelly = require("jelly")
local Scenery = require("scenery")
local Walker = require("walker")

local W, H = Game.WIDTH, Game.HEIGHT
local PALETTE = {
  light = { 1.0, 0.78, 0.84 }, body = { 0.96, 0.38, 0.55 }, deep = { 0.74, 0.16, 0.40 },
  outline = { 0.36, 0.05, 0.20, 1 }, trail = { 1.0, 0.88, 0.93, 0.9 },
  walker = { far = { 0.84, 0.50, 0.22, 1 }, near = { 1.0, 0.70, 0.32, 1 }, outline = { 0.30, 0.14, 0.10, 1 },
    face = { 0.22, 0.08, 0.06, 1 }, ghost = { 1.0, 0.97, 0.9, 0.55 } },
}

local state = {}  -- everything the loop below shares

-- The keys a scripted run presses, by frame: the walker hops (7), its style goes off (6) and on
-- again (6), so --print shows each doing what it does.
local SCRIPTED_KEYS = { [60] = "7", [240] = "6", [380] = "6" }

-- --frames N, --screenshot PATH, --print; anything else is an error naming it.
local function parse_arguments(args)
  local options, i = {}, 1
  while i <= #args do
    local a = args[i]
    if a == "--frames" then
      options.frames = tonumber(args[i + 1])
      if not options.frames or options.frames < 1 or options.frames % 1 ~= 0 then
        return nil, "--frames needs a whole number of frames >= 1, not " .. tostring(args[i + 1])
      end
      i = i + 2
    elseif a == "--screenshot" then
      options.screenshot = args[i + 1]
      if not options.screenshot then return nil, "--screenshot needs a file name" end
      i = i + 2
    elseif a == "--print" then
      options.print, i = true, i + 1
    else
      return nil, "unknown argument '" .. tostring(a) .. "' (use --frames N, --screenshot OUT.png, --print)"
    end
  end
  if options.screenshot and not options.frames then return nil, "--screenshot needs --frames N" end
  return options
end

-- The repository the game sits in (examples/love/..): where toonamp.lua looks for build folders
-- and the header.
local function repository_root()
  local source = love.filesystem.getSource()
  return source:gsub("/+$", "") .. "/../.."
end

local function start(options)
  local toonamp, err = require("toonamp").load({ root = repository_root() })
  if not toonamp then return nil, err end
  state.toonamp, state.options = toonamp, options
  local scripted = options.frames ~= nil
  assert(love.window.setMode(W, H, { vsync = scripted and 0 or 1, resizable = false, highdpi = false }))
  love.window.setTitle("Jelly jump - toonamp " .. toonamp.version .. " via LuaJIT FFI")
  love.graphics.setDefaultFilter("linear", "linear")
  state.canvas = love.graphics.newCanvas(W, H, { msaa = 4 })
  state.font = love.graphics.newFont(14)
  state.title_font = love.graphics.newFont(20)
  state.world = toonamp.new_world()
  state.game = Game.new()
  state.jelly = Jelly.new(toonamp, state.world, state.game.x, state.game.y, Game.RADIUS)
  state.scenery = Scenery.new(Game)
  -- The passer-by needs libtoonamp_io and assets/clips/walk.bvh; without them the game plays on.
  local walker, why = Walker.new(toonamp, repository_root(), 640, Game.FLOOR, W)
  if not walker then io.stderr:write("jelly: playing without the walker: " .. tostring(why) .. "\n") end
  state.walker = walker
  state.frame, state.time, state.jump_queued, state.jump_was_held = 0, 0, false, false
  state.jelly:read()
  if options.print then
    io.write(string.format("# toonamp %s (%s): frame x y ratio ground trails walker style clip (x, y: the "
      .. "outline's centre; ratio: its width/height, 1 at rest; walker: the passer-by's hips x, - without it; "
      .. "style: its amount and the px its joints are from its twin's without it; clip: walk or hop)\n",
      toonamp.version, toonamp.library_path))
  end
  return true
end

-- The keys held now: the script's in a scripted run, else the keyboard's.
local function read_input()
  local input
  if state.options.frames then
    input = Game.scripted_input(state.frame + 1)
  else
    local down = love.keyboard.isDown
    input = { left = down("left", "a"), right = down("right", "d"), jump = down("up", "space", "w") }
  end
  input.jump_pressed = state.jump_queued or (input.jump and not state.jump_was_held)
  state.jump_queued, state.jump_was_held = false, input.jump
  return input
end

-- One fixed step: the game's physics, then toonamp: place, step, read the deformed jelly.
local function step()
  if state.options.frames and SCRIPTED_KEYS[state.frame + 1] then love.keypressed(SCRIPTED_KEYS[state.frame + 1]) end
  local input = read_input()
  local event = state.game:step(input, state.jelly)
  state.jelly:place(state.game.x, state.game.y)
  if event == "landed" then state.jelly:impact(state.game.last_landing_speed) end
  state.toonamp.check(state.toonamp.C.toonamp_world_step(state.world, Game.DT), "step the world")
  state.jelly:read()
  if state.walker then state.walker:step(Game.DT) end
  state.frame, state.time = state.frame + 1, state.time + Game.DT
  if state.options.print then
    local j = state.jelly
    local w = state.walker
    local walker = w and string.format("%.2f style %.2f %.3f clip %s", w:hips_x(), w:style_now(), w.style_offset,
      w.clip_name) or "- style - - clip -"
    io.write(string.format("frame %d x %.2f y %.2f ratio %.4f ground %d trails %d walker %s\n", state.frame,
      j.centre_x, j.centre_y, j.ratio, state.game.ground and 1 or 0, j.trail_count, walker))
  end
end

local function draw_hud()
  local g = love.graphics
  local lines = {
    "Arrows / A D: move     Up / Space / W: jump (hold for higher)     R: reset     Esc: quit",
  }
  local toggles = {}
  for k, t in ipairs(Jelly.TOGGLES) do
    toggles[#toggles + 1] = string.format("%d %s: %s", k, t.label, state.jelly.enabled[k] and "on" or "off")
  end
  lines[2] = table.concat(toggles, "    ")
  if state.walker then
    lines[3] = string.format("the walker:    5 exaggerated walk: %s    6 swagger: %.2f (- and = change it)    7 hop",
      state.walker.exaggerated and "on" or "off", state.walker:style_now())
  end
  g.setColor(0.1, 0.04, 0.14, 0.45)
  g.rectangle("fill", 12, 12, W - 24, lines[3] and 88 or 64, 10, 10)
  g.setFont(state.title_font)
  g.setColor(1, 1, 1, 1)
  g.print("Jelly jump", 24, 18)
  g.setFont(state.font)
  g.setColor(1, 0.93, 0.97, 1)
  g.print(lines[1], 150, 19)
  g.setColor(0.85, 0.9, 1, 1)
  g.print(lines[2], 150, 43)
  if lines[3] then g.print(lines[3], 150, 67) end
  local score = string.format("gems %d", state.game.score)
  g.setFont(state.title_font)
  g.setColor(1, 0.85, 0.35, 1)
  g.print(score, W - 24 - state.title_font:getWidth(score), H - 40)
  g.setFont(state.font)
  g.setColor(1, 1, 1, 0.75)
  local credit = "juice by toonamp " .. state.toonamp.version .. " through LuaJIT's FFI"
  if state.options.frames then credit = credit .. string.format("   (scripted run, frame %d)", state.frame) end
  g.print(credit, 24, H - 32)
end

local function draw()
  local g = love.graphics
  g.setCanvas(state.canvas)
  g.clear(0, 0, 0, 1)
  state.scenery:draw_back(state.time)
  state.scenery:draw_ground()
  if state.walker then state.walker:draw(PALETTE.walker) end
  state.scenery:draw_gems(state.game.gems, state.time)
  local j = state.jelly
  local height, surface = state.game:height_above_ground()
  state.scenery:draw_shadow(j.centre_x, j.box[3] - j.box[1], height, surface)
  j:draw_trails(PALETTE.trail)
  j:draw(PALETTE)
  draw_hud()
  g.setCanvas()
  g.setColor(1, 1, 1, 1)
  g.setBlendMode("replace")  -- the canvas is opaque; it replaces the window's pixels
  g.draw(state.canvas)
  g.setBlendMode("alpha")
end

-- Writes the canvas (the frame just drawn) to `path` as PNG, exactly there.
local function save_screenshot(path)
  local data = state.canvas:newImageData():encode("png")
  local f, err = io.open(path, "wb")
  if not f then error("--screenshot: cannot write " .. path .. ": " .. tostring(err), 0) end
  f:write(data:getString())
  f:close()
end

function love.keypressed(key)
  if key == "escape" then love.event.quit(0)
  elseif key == "r" then state.game:reset(); state.jelly:reset()
  elseif key == "up" or key == "space" or key == "w" then state.jump_queued = true
  else
    local k = tonumber(key)
    if k and Jelly.TOGGLES[k] then state.jelly:toggle(k) end
    if state.walker then
      if k == #Jelly.TOGGLES + 1 then state.walker:toggle()
      elseif k == #Jelly.TOGGLES + 2 then state.walker:toggle_style()
      elseif k == #Jelly.TOGGLES + 3 then state.walker:start_hop()
      elseif key == "-" then state.walker:toggle_style(-0.25)
      elseif key == "=" then state.walker:toggle_style(0.25) end
    end
  end
end

local function fail(message)
  io.stderr:write("jelly: " .. tostring(message) .. "\n")
  io.stderr:flush()
  return function() return 1 end
end

-- The loop: a scripted run steps exactly --frames times at Game.DT, whatever the real time;
-- play steps at Game.DT too, as many steps as real time asks (the same physics either way).
function love.run()
  local options, err = parse_arguments(love.arg.parseGameArguments(arg))
  if not options then return fail(err) end
  if options.frames then
    -- No error screen waiting for a key: the message and a non-zero exit.
    love.errorhandler = function(msg)
      io.stderr:write("jelly: " .. debug.traceback(tostring(msg), 2) .. "\n")
      io.stdout:flush()
      return function() return 1 end
    end
  end
  local ok, why = start(options)
  if not ok then return fail(why) end
  love.timer.step()
  local pending = 0
  return function()
    love.event.pump()
    for name, a, b, c, d, e, f in love.event.poll() do
      if name == "quit" then return a or 0 end
      if love.handlers[name] then love.handlers[name](a, b, c, d, e, f) end
    end
    if options.frames then
      step()
    else
      pending = math.min(pending + love.timer.step(), 0.25)
      while pending >= Game.DT do
        step()
        pending = pending - Game.DT
      end
    end
    if options.frames or love.graphics.isActive() then
      draw()
      love.graphics.present()
    end
    if options.frames and state.frame >= options.frames then
      if options.screenshot then save_screenshot(options.screenshot) end
      io.stdout:flush()
      return 0
    end
    if not options.frames then love.timer.sleep(0.001) end
  end
end
