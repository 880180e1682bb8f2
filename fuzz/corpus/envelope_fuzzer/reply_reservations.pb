B*:(
&
spectrometerrobotsample1 (È0„