"""The operator's console: a person runs the teleoperated robot from a web page.

    messages.py    what a browser may send, validated (anything else is logged and ignored)
    server.py      ConsoleServer: aiohttp + WebSockets in a thread of its own; token, one controller
    stream.py      FrameStreamer: the scene rendered (sitrobot.render.cameras), JPEG, to the page
    operator.py    WebOperator: one trial's bridge between the simulation and the person
    session.py     Console: server + streamer + pacing for a run of trials; the page between trials
    cli_options.py the shared --operator web/web-drive, --host, --port, --operator-timeout options
    study.py       `sitrobot study`: a participant through a counterbalanced sequence of conditions
    order.py       counterbalancing schemes (balanced Latin square, fixed, seeded shuffle)
    assets/        the page, its script and style sheet (package data: nothing comes from a CDN)

Frames are rendered in the simulation's thread through the same dm_control contexts as the videos
(one rendering path per process, see sitrobot.render.gl); the server only ships bytes. Importing this
package loads neither MuJoCo nor dm_control nor aiohttp.
"""
